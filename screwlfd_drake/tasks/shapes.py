"""Registering primitive shapes with contact and colour on a body."""

from pydrake.geometry import Box, ProximityProperties, AddContactMaterial
from pydrake.math import RigidTransform
from pydrake.multibody.plant import CoulombFriction


def contact_properties(stiffness, dissipation, friction, relaxation_time=None) -> ProximityProperties:
    """Point contact material; SAP reads `relaxation_time`, TAMSI and the
    Lagged/Similar approximations `dissipation` (Hunt-Crossley)."""
    props = ProximityProperties()
    AddContactMaterial(dissipation=dissipation, point_stiffness=stiffness,
                       friction=CoulombFriction(friction, friction), properties=props)
    if relaxation_time is not None:
        props.AddProperty("material", "relaxation_time", relaxation_time)
    return props


def add_box(plant, body, name, size, xyz, props, rgba, collide=True):
    """A box of `size` centred at `xyz` in the body frame, visual and (optionally) collision."""
    X = RigidTransform(list(xyz))
    plant.RegisterVisualGeometry(body, X, Box(*size), name, rgba)
    if collide:
        plant.RegisterCollisionGeometry(body, X, Box(*size), name, props)
