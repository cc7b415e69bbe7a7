"""Registering primitive shapes with contact and colour on a body."""

from pydrake.geometry import Box, ProximityProperties, AddContactMaterial
from pydrake.math import RigidTransform
from pydrake.multibody.plant import CoulombFriction


def contact_properties(stiffness, dissipation, friction) -> ProximityProperties:
    props = ProximityProperties()
    AddContactMaterial(dissipation=dissipation, point_stiffness=stiffness,
                       friction=CoulombFriction(friction, friction), properties=props)
    return props


def add_box(plant, body, name, size, xyz, props, rgba, collide=True):
    """A box of `size` centred at `xyz` in the body frame, visual and (optionally) collision."""
    X = RigidTransform(list(xyz))
    plant.RegisterVisualGeometry(body, X, Box(*size), name, rgba)
    if collide:
        plant.RegisterCollisionGeometry(body, X, Box(*size), name, props)
