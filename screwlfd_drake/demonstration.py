"""The Demonstration type and its file formats (a contract: see DESIGN.md).

`.npz` keys, one sample per row (N samples):
  t (N,) s strictly increasing; p_WE (N,3) m; quat_WE (N,4) w,x,y,z unit;
  force_E (N,3) N and torque_E (N,3) Nm, measured on the tool, EE frame;
  optional gripper_closed (N,), boundaries (K,) sample indices where a
  contact segment starts, contact_onset () sample index of first contact.
`.csv`: header `t,px,py,pz,qw,qx,qy,qz,fx,fy,fz,tx,ty,tz[,gripper_closed]`.
"""

from dataclasses import dataclass
from typing import Optional

import numpy as np


@dataclass
class Demonstration:
    """One kinesthetic demonstration, sampled (ideally at 1 kHz)."""

    t: np.ndarray
    p_WE: np.ndarray
    quat_WE: np.ndarray
    force_E: np.ndarray
    torque_E: np.ndarray
    gripper_closed: Optional[np.ndarray] = None
    boundaries: Optional[np.ndarray] = None
    contact_onset: Optional[int] = None

    @property
    def num_samples(self):
        return len(self.t)
