# A closed convex polyhedron {v | n_i . v <= d_i for every face i}, in header-less form
# (the enclosing message carries the frame). Units: metres.
# normals[i] is the unit OUTWARD normal of face i; points[i] is a point on that face's
# plane, so d_i = normals[i] . points[i].
geometry_msgs/Vector3[] normals
geometry_msgs/Point[] points
geometry_msgs/Point seed   # a point strictly inside (m), e.g. the path point it grew from
