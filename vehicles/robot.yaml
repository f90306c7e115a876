# A small laboratory robot: Wang & Cartmell (1998), Table I, column (c).
name: robot
description: Small laboratory robot, Wang & Cartmell Table I (c)
width: 1.5           # W, body width, m
front_overhang: 0.2  # TF, m
wheelbase: 1.1       # L, m
rear_overhang: 0.2   # TB, m
length: 1.5          # TL = TF + L + TB, m
max_steer_deg: 40    # steering limit, degrees
offset: 2.0          # default lateral offset Y, m
