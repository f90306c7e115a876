# A MATLAB vehicleDimensions object written out property by property
# (Automated Driving Toolbox; the toolbox's default passenger car).
Length: 4.7
Width: 1.8
Height: 1.4
Wheelbase: 2.8
RearOverhang: 1.0
FrontOverhang: 0.9
WorldUnits: meters
