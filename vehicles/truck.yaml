# A long commercial rigid vehicle: Wang & Cartmell (1998), Table I, column (a).
name: truck
description: Commercial rigid vehicle (long vehicle), Wang & Cartmell Table I (a)
width: 2.5           # W, body width, m
front_overhang: 1.3  # TF, m
wheelbase: 6.2       # L, m
rear_overhang: 2.5   # TB, m
length: 10.0         # TL = TF + L + TB, m
max_steer_deg: 40    # steering limit, degrees
offset: 3.5          # default lateral offset Y, m
