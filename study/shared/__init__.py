"""What every stage shares: errors and exit codes, atomic files, the table reader, responses, study kinds, channels.
Imported by any module; it imports nothing else of ``study``, so it can close no import cycle.

:mod:`~study.shared.errors` (input problems, exit codes), :mod:`~study.shared.files` (atomic writes,
output checks), :mod:`~study.shared.tables` (the one CSV reader), :mod:`~study.shared.responses` and
:mod:`~study.shared.study_kinds` (the registries of responses and study kinds),
:mod:`~study.shared.channels` (the recorded signals and seats, shared by the model's probe and the run).
"""
