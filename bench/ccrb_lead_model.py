#!/usr/bin/env python3
"""The see-through lead that seed 001 eq. 13-15 can give on the ccrb scenario with perfect perception.

The ccrb geometry (tools/sim/scenarios/ccrb.cc): three 4.6 m cars at 50 km/h, headway H bumper to bumper
between consecutive ones; the target brakes at t = 0 at a m/s^2, the middle car 1 s later at the deceleration
that stops it 2 m behind (at least a); the ego does not react. Warning (core/engine/collision_warning.h): TTC
below a threshold or the gap below r = dv^2 / (2 * 2 m/s^2) + dv * 1 s, closing at >= 0.5 m/s. Own sensors see the
middle car; cooperation also the target, with `see_through_s` as its TTC threshold (docs/fleet.md "See-through
lead"). Prints, per case and threshold, the times after the target's braking and the gain of cooperation.
"""
import sys

V, L, REACTION, GAMMA, T_RS, WARN = 50 / 3.6, 4.6, 1.0, 2.0, 1.0, 2.0


def position(t, brake_t, decel):
    if t < brake_t:
        return V * t, V
    tau = min(t - brake_t, V / decel)
    return V * brake_t + V * tau - 0.5 * decel * tau * tau, max(0.0, V - decel * (t - brake_t))


def warns(gap, dv, threshold):
    return dv >= 0.5 and (gap / dv < threshold or gap < dv * dv / (2 * GAMMA) + dv * T_RS)


def case(decel, headway, see_through_s):
    room = headway - 2.0 + V * V / (2 * decel) - V * REACTION
    middle_decel = max(decel, V * V / (2 * room))
    own = coop = None
    t = 0.0
    while t < 30.0 and (own is None or coop is None):
        ego = V * t
        middle, v_middle = position(t, REACTION, middle_decel)
        target, v_target = position(t, 0.0, decel)
        gap_middle = middle + headway + L - ego - L
        gap_target = target + 2 * (headway + L) - ego - L
        if gap_middle <= 0:
            break
        w_middle = warns(gap_middle, V - v_middle, WARN)
        w_target = warns(gap_target, V - v_target, max(WARN, see_through_s))
        if own is None and w_middle:
            own = t
        if coop is None and (w_middle or w_target):
            coop = t
        t += 0.001
    return own, coop


if __name__ == "__main__":
    thresholds = [float(x) for x in sys.argv[1:]] or [WARN, 5.0, 10.0, 15.0]
    for s in thresholds:
        for decel in (2.0, 6.0):
            for headway in (12.0, 40.0):
                own, coop = case(decel, headway, s)
                print(f"see-through TTC {s:4.1f} s  decel {decel} m/s^2  headway {headway:4.1f} m: "
                      f"own warning {own:.2f} s, cooperative {coop:.2f} s, gain {own - coop:+.2f} s")
