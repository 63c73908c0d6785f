"""The 3-D multibody tracked-vehicle model (Exudyn). With ``study.simulate`` the only code importing Exudyn.

Modules: ``geometry`` (belt path, loop closure, placement; numpy only), ``meshes`` (contact
triangle meshes), ``builder`` (bodies, bushings, GeneralContact), ``drive`` (speed controller),
``probe`` (state read-out, imposed forward speed), ``free_decay`` (bounce/pitch frequencies),
``stability`` (explicit step limit estimate), ``exu`` (the Exudyn import, fast module).
"""
