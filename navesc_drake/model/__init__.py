"""Pure maths, scalar-generic where the model needs it: shapes and worlds, the navigation function, the
source field, footprints, k policies, the lidar's geometry, wheel kinematics, the dither and the averaged
model's closed forms. No Drake systems here."""

__all__: list[str] = []  # the modules are the API: import from them
