# parameters_vehicle4.yaml of the CommonRoad vehicle models (commonroad-vehicle-models 3.0.2, as
# published), kept unchanged below this header: a truck with an on-axle trailer. Its licence:
#
#   BSD 3-Clause License
#
#   Copyright 2020 Technical University of Munich, Professorship of Cyber-Physical Systems.
#
#   Redistribution and use in source and binary forms, with or without
#   modification, are permitted provided that the following conditions are met:
#
#   1. Redistributions of source code must retain the above copyright notice,
#      this list of conditions and the following disclaimer.
#
#   2. Redistributions in binary form must reproduce the above copyright notice,
#      this list of conditions and the following disclaimer in the documentation
#      and/or other materials provided with the distribution.
#
#   3. Neither the name of the copyright holder nor the names of its
#      contributors may be used to endorse or promote products derived from
#      this software without specific prior written permission.
#
#   THIS SOFTWARE IS PROVIDED BY THE COPYRIGHT HOLDERS AND CONTRIBUTORS "AS IS"
#   AND ANY EXPRESS OR IMPLIED WARRANTIES, INCLUDING, BUT NOT LIMITED TO, THE
#   IMPLIED WARRANTIES OF MERCHANTABILITY AND FITNESS FOR A PARTICULAR PURPOSE ARE
#   DISCLAIMED. IN NO EVENT SHALL THE COPYRIGHT HOLDER OR CONTRIBUTORS BE LIABLE
#   FOR ANY DIRECT, INDIRECT, INCIDENTAL, SPECIAL, EXEMPLARY, OR CONSEQUENTIAL
#   DAMAGES (INCLUDING, BUT NOT LIMITED TO, PROCUREMENT OF SUBSTITUTE GOODS OR
#   SERVICES; LOSS OF USE, DATA, OR PROFITS; OR BUSINESS INTERRUPTION) HOWEVER
#   CAUSED AND ON ANY THEORY OF LIABILITY, WHETHER IN CONTRACT, STRICT LIABILITY,
#   OR TORT (INCLUDING NEGLIGENCE OR OTHERWISE) ARISING IN ANY WAY OUT OF THE USE
#   OF THIS SOFTWARE, EVEN IF ADVISED OF THE POSSIBILITY OF SUCH DAMAGE.

# parameters_vehicle4 - parameter set of the kinematic single track model with on-axle trailer (truck model)

# see Althoff, M. and Würsching, G. "CommonRoad: Vehicle Models", 2020, (pp. 6-8)
# <https://gitlab.lrz.de/tum-cps/commonroad-vehicle-models/blob/master/vehicleModels_commonRoad.pdf>

# vehicle body dimensions
# vehicle length [m]
l: 5.1
# vehicle width [m]
w: 2.55

# steering constraints
steering:
  # minimum steering angle [rad]
  max: 0.55
  # maximum steering angle [rad]
  min: -0.55
  # minimum steering velocity [rad/s]
  v_max: 0.7103
  # maximum steering velocity [rad/s]
  v_min: -0.7103

# longitudinal constraints
longitudinal:
  # maximum absolute acceleration [m/s^2]
  a_max: 11.5
  # maximum velocity [m/s]
  v_max: 22.22
  # minimum velocity [m/s]
  v_min: -2.78
  # switching velocity [m/s]
  v_switch: 7.824

# axes distances
# distance from spring mass center of gravity to front axle [m]  LENA
a: 1.8
# distance from spring mass center of gravity to rear axle [m]  LENB
b: 1.8


# trailer parameters
trailer:
# trailer length [m]
  l: 13.6
# trailer width [m]
  w: 2.55
# hitch length [m]
  l_hitch: 12.0
# total system length [m]
  l_total: 16.5
# trailer wheelbase [m]
  l_wb: 8.1
