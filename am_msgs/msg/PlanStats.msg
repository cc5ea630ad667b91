# Figures of one planning run. Times in milliseconds, lengths in metres.
float64 corridor_time_ms    # map search + convex decomposition
float64 nlp_time_ms         # NLopt SLSQP time, all refinement rounds
float64 total_time_ms
uint32 iterations           # SLSQP objective evaluations, all rounds
uint32 segments             # polynomial segments of the result
float64 cost_x              # integral of l1 |jerk|^2 (time integral, unweighted)
float64 cost_psi            # integral of yaw rate^2
float64 cost_theta          # integral of |joint rate|^2
float64 arrival_time_s      # T (s)
float64 path_length_m       # multirotor path length (m)
float64 min_clearance_m     # smallest distance of the robot hull to the corridor boundary (m)
float64 max_violation       # largest constraint violation of the returned solution
# The exact audit that gated the result (every audit_dt_s and at T): the robot hull rotated by
# the full attitude against the true obstacle geometry (the map's boxes when known, and its
# occupied voxels always), the limits, the joint angles and the goal. A SUCCESS always passed.
bool audit_passed
string audit_violation          # the first violation ('' when passed): check, time, amount
float64 audit_dt_s              # sampling step of the audit (s)
float64 audit_min_box_separation_m    # smallest hull-box separation (m; < 0 penetration; capped at 0.2)
float64 audit_min_voxel_separation_m  # smallest hull-voxel separation (m; < 0 penetration; capped at 0.2)
uint32 audit_repairs            # re-solves with a larger margin after an audit finding
float64 audit_time_ms           # time spent in the audit (part of total_time_ms)
# Path search (issue 12): the clearance the corridor's path was searched with (tried from
# planner.corridor.inflation_radius down to what the hull passes), and how many were tried.
float64 search_clearance_m      # m
uint32 corridor_attempts
bool corridor_regrown           # grown again holding the hull along its segments: an overlap of the first corridor was too thin for the hull at any yaw
# Windowed solve (issue 12): long corridors are solved as consecutive coupled NLPs over a few
# segments each (planner.window_segments); 0 = one NLP over the whole corridor.
uint32 windows
bool window_refit               # the windowed result was replaced by the one C^4 spline through its waypoints
