# lgsst example map (ROS map_server format)
image: warehouse-png.png
resolution: 0.05
origin: [0.0, 0.0, 0.0]
negate: 1
occupied_thresh: 0.65
free_thresh: 0.196
mode: trinary
