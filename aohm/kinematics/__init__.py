"""Forward kinematics, spherical geometry, the reach solver and joint positioning."""
