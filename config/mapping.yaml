# Mapping nodelet (am_mapping/MappingNodelet). Units: metres.
frame_id: map
bounds_min: [-2.5, -3.5, -0.5]
bounds_max: [2.5, 3.5, 3.0]
