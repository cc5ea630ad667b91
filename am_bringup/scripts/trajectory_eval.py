"""Evaluating an am_msgs/CoupledTrajectory in Python (flight_report and the rostests)."""


def poly(c, tau, deriv=0):
    """k-th derivative of sum_j c_j tau^j."""
    total = 0.0
    for j in range(deriv, len(c)):
        f = 1.0
        for m in range(deriv):
            f *= j - m
        total += f * c[j] * tau ** (j - deriv)
    return total


def sample(msg, t, deriv=0):
    """[x, y, z, yaw, theta1, theta2] (or a derivative) of a CoupledTrajectory at t (s from its start)."""
    t = max(0.0, min(t, sum(msg.durations)))
    i = 0
    while i + 1 < len(msg.durations) and t > msg.durations[i]:
        t -= msg.durations[i]
        i += 1
    np, ny, nj = msg.position_degree + 1, msg.yaw_degree + 1, msg.joint_degree + 1
    out = [poly(msg.position_coeffs[(i * 3 + d) * np:(i * 3 + d + 1) * np], t, deriv) for d in range(3)]
    out.append(poly(msg.yaw_coeffs[i * ny:(i + 1) * ny], t, deriv))
    out += [poly(msg.joint_coeffs[(i * 2 + j) * nj:(i * 2 + j + 1) * nj], t, deriv) for j in range(2)]
    return out
