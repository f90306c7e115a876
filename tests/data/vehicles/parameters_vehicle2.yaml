# CommonRoad vehicle parameters (the layout of the CommonRoad vehicle models'
# parameters_vehicle*.yaml): vehicle 2, a BMW 320i. SI units, angles in radians.

# vehicle body dimensions
l: 4.508  # vehicle length [m]
w: 1.610  # vehicle width [m]

# steering constraints
steering:
  min: -1.066  # minimum steering angle [rad]
  max: 1.066  # maximum steering angle [rad]
  v_min: -0.4  # minimum steering velocity [rad/s]
  v_max: 0.4  # maximum steering velocity [rad/s]
  kappa_dot_max: 0.4  # maximum curvature change
  kappa_dot_dot_max: 20  # maximum curvature rate rate

# longitudinal constraints
longitudinal:
  v_min: -13.9  # minimum velocity [m/s]
  v_max: 45.8  # maximum velocity [m/s]
  v_switch: 4.755  # switching velocity [m/s]
  a_max: 11.5  # maximum absolute acceleration [m/s^2]
  j_max: 10.0e+3  # maximum longitudinal jerk [m/s^3]
  j_dot_max: 10.0e+3  # maximum longitudinal jerk change [m/s^4]

# masses
m: 1093.3  # vehicle mass [kg]
m_s: 965.5  # sprung mass [kg]

# axes distances
a: 1.156  # distance from spring mass center of gravity to front axle [m]
b: 1.422  # distance from spring mass center of gravity to rear axle [m]

# moments of inertia of sprung mass
I_Phi_s: 244.0  # moment of inertia for sprung mass in roll [kg m^2]
I_y_s: 1342.2  # moment of inertia for sprung mass in pitch [kg m^2]
I_z: 1791.6  # moment of inertia for sprung mass in yaw [kg m^2]
