# The vehicle of the public parking-benchmark vector format (poses of the rear-axle midpoint).
# Steering limit 0.75 rad, written in degrees: 0.75 * 180 / pi = 42.97183463481174 (radians() gives 0.75 back).
name: benchmark-car
description: Passenger car of the public parking benchmark (vector format), steering limit 0.75 rad
width: 1.942                    # W, body width, m
front_overhang: 0.96            # TF, m
wheelbase: 2.8                  # L, m
rear_overhang: 0.929            # TB, m
length: 4.689                   # TL = TF + L + TB, m
max_steer_deg: 42.97183463481174  # steering limit, degrees (0.75 rad)
offset: 2.9                     # default lateral offset Y of a parallel transfer, m (1.5 W, as the built-in car)
