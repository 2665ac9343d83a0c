"""``hexa tune``: PID gains from the models of a motors file (``hexa sysid``'s output, or the package's Table 1) by
Ziegler-Nichols (ultimate gain of the sampled loop) or SIMC; writes them into a motors file and, with
``--ros-params``, a --params-file for the six motor PID nodes (kp, ki, kd and kff = a/c).
"""
from __future__ import annotations

import argparse
from pathlib import Path

import yaml

from ..tuning import DEFAULT_TAU_C, RULES


def _run(args: argparse.Namespace) -> int:
    from hexa_description import load_motors
    from hexa_description.motors import write_motors

    from ..tuning import tune

    motors = load_motors(args.model)
    tunings = [tune(args.rule, m.model, args.period, args.tau_c, args.delay_samples) for m in motors.motors]
    print(f"rule {args.rule}, period {args.period * 1e3:g} ms, {args.delay_samples} sample(s) of delay")
    print("motor        kp          ki        kd   details")
    for i, t in enumerate(tunings):
        details = ", ".join(f"{k} {v}" for k, v in t.details.items())
        print(f"{i + 1:5d} {t.gains.kp:10.4f} {t.gains.ki:11.4f} {t.gains.kd:9.4f}   {details}")
    write_motors(args.out, gains={i: t.gains for i, t in enumerate(tunings)}, base=args.model,
                 comment=f"PID gains by `hexa tune --rule {args.rule}` (period {args.period} s, tau_c {args.tau_c} s) "
                         f"from the models of {args.model or 'the package motors.yaml'}")
    print(f"wrote {args.out}")
    if args.ros_params:
        pairs = enumerate(zip(tunings, motors.motors, strict=True))
        doc = {f"motor_{i + 1}_pid": {"ros__parameters": {
            "kp": round(t.gains.kp, 4), "ki": round(t.gains.ki, 4), "kd": round(t.gains.kd, 4),
            "kff": round(m.model.a / m.model.c, 4)}} for i, (t, m) in pairs}
        args.ros_params.write_text(yaml.safe_dump(doc, sort_keys=False, default_flow_style=None))
        print(f"wrote {args.ros_params}")
    return 0


def register(sub) -> None:
    parser = sub.add_parser("tune", help="PID gains from identified motor models", description=__doc__)
    parser.add_argument("--model", type=Path, help="motors file with the models (default: the package's Table 1)")
    parser.add_argument("--rule", choices=RULES, default="simc")
    parser.add_argument("--tau-c", type=float, default=DEFAULT_TAU_C, help="SIMC closed-loop time constant [s]")
    parser.add_argument("--period", type=float, default=0.005, help="control period [s]")
    parser.add_argument("--delay-samples", type=int, default=1, help="periods of computation/transport delay")
    parser.add_argument("--out", type=Path, default=Path("tuned_motors.yaml"), help="motors file to write")
    parser.add_argument("--ros-params", type=Path, help="also write a --params-file for the motor PID nodes")
    parser.set_defaults(func=_run)
