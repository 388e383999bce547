"""The PR2 robot: model files, Pinocchio kinematics and IK, reachability and visibility."""
