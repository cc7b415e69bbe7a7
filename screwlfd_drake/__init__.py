"""screwlfd_drake: forward and reverse contact-rich skills from one demonstration.

Free-space motion is a Cartesian DMP; contact motion is a sequence of screw
primitives found by twist-direction segmentation and fitted on se(3); both are
executed as a Drake systems diagram on a (simulated or real) Franka Panda with
a wrist force/torque sensor.
"""

__version__ = "0.1.0"
