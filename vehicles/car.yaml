# An ordinary car: Wang & Cartmell (1998), Table I, column (b).
# Table I prints R_min = 2.38 m for this car; L / tan(40 deg) = 2.860 m (a misprint).
name: car
description: Ordinary car (medium-sized vehicle), Wang & Cartmell Table I (b)
width: 1.6           # W, body width, m
front_overhang: 0.6  # TF, front bumper ahead of the front axle, m
wheelbase: 2.4       # L, m
rear_overhang: 0.8   # TB, rear bumper behind the rear axle, m
length: 3.8          # TL = TF + L + TB, m
max_steer_deg: 40    # steering limit, degrees
offset: 2.4          # default lateral offset Y of a parallel transfer, m
