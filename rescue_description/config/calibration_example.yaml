# Measured sensor mounts of one robot (here: a Lurker whose scan laser sits 5 mm further forward and 2 mm lower than
# the drawing, turned 0.5 deg left), overriding rescue_description's nominal joint origins. Give only the joints you
# measured; xyz in m, rpy in rad (URDF: fixed axes, roll about x, then pitch about y, then yaw about z), both
# relative to the joint's parent link. A joint the URDF lacks, or a file that does not parse, stops the launch with
# what is wrong.
#   roslaunch rescue_launch lurker.launch agent:=lurker1 calibration:=$(rospack find rescue_description)/config/calibration_example.yaml
robot: lurker   # optional: checked against the URDF's <robot name>
joints:
  laser_joint: {xyz: [0.105, 0.0, 0.298], rpy: [0.0, 0.0, 0.0087]}
