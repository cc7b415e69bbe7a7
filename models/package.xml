<?xml version="1.0"?>
<package format="2">
  <name>screwlfd_models</name>
  <version>0.1.0</version>
  <description>Panda arm, wrist F/T sensor, hand and task fixtures for screwlfd_drake, written from Franka's published kinematics.</description>
  <maintainer email="screwlfd@localhost">screwlfd_drake</maintainer>
  <license>MIT</license>
</package>
