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
