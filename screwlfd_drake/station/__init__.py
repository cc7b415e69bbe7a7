"""Stations: one port list, two implementations.

  sim_station.build_sim_station(task, ...)      MultibodyPlant + SceneGraph (SAP, 1 ms)
  hardware_station.build_hardware_station(lcm)  the real Panda over LCM

Ports of both: in `panda.position` (7), `hand.command` (1); out
`panda.state_estimated` (14), `X_WE_measured` (RigidTransform),
`wrench_E_measured` (6, [tx, ty, tz, fx, fy, fz], environment on tool, in E
about E), `hand.state` (2). cartesian_stage.make_pose_to_joint_stage turns
a pose command into `panda.position` on the controller side.
"""
