"""The 3-D multibody tracked-vehicle model (Exudyn). With ``study.run`` the only code importing Exudyn.

Subsystems, each built from its own block of the vehicle file into one ``assembly.Assembly``:
``hull``, ``sprocket``, ``idler`` (on its crank, with the hydraulic tensioner), ``suspension`` (arm,
torsion bar, damper, bump stop), ``rollers``, ``track`` (shoes and pins); ``builder`` wires them.
Contact: ``contact`` owns every pair's law (Hunt-Crossley, Hertz rims, friction; the reference
path's linear laws), ``vehicle_contact`` and ``contact_kernel`` the compiled path (one force object,
numba; ``numba_cache`` where it is compiled to), ``general_contact`` the reference path (Exudyn's
GeneralContact). Also: ``geometry`` (belt path, loop closure, placement, the idler's crank and the
static track tension; numpy only), ``meshes`` (triangle meshes of the reference path), ``inertia``,
``drive`` (speed controller), ``probe`` (state read-out, imposed speed, drive torques), ``solver``
(Exudyn's settings of a phase), ``settled`` (stored settled states), ``free_decay`` (bounce/pitch
frequencies, the drop test), ``stability`` (explicit step limit estimate), ``exu`` (the Exudyn
import, fast module).
"""
