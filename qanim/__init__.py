"""qanim — rotations and articulated animation, a Jupyter textbook and its library.

The chapters in ``chapters/`` derive each formula in NumPy first and then use the version
here. Conventions: quaternions are scalar first ``(w, x, y, z)``, Hamilton algebra, active
rotations of column vectors, ``q1 * q2`` applies ``q2`` first (see chapter 04).
"""

from qanim.constraints import swing_twist
from qanim.interpolate import nlerp, slerp, squad, squad_controls
from qanim.quaternion import Quaternion
from qanim.skeleton import Skeleton

__all__ = ["Quaternion", "Skeleton", "nlerp", "slerp", "squad", "squad_controls", "swing_twist"]
__version__ = "0.1.0"
