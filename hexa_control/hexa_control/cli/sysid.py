"""``hexa sysid``: identify eq. (24) per motor from sine sweeps and write a motors file (motors.yaml's format) and
a plot.

Sources (``--source``): ``sim``, the simulator in-process (default; ``--mechanism rotors_only`` for unloaded
motors, which get a biased sweep, or ``hexa`` for the assembled robot); ``ros``, the robot's topics (the plant node
or the bridge; without the motor PID nodes, which command the same topics): the assembled robot's held sweep,
one motor at a time; or ``--bag`` a rosbag2 bag of /joint_states and /motor_<i>/command recorded during a sweep.
"""
from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path

# the simulator, scipy and rclpy are imported when the command runs, not when `hexa` builds its parser

SWEEP_ATTEMPTS = 3   # --source ros: a sweep during which the board's watchdog tripped is done again, this often


def read_bag(path: Path, motors: list[int]):
    """[(motor, Sweep)] from a bag: /joint_states positions and /motor_<i>/command (their effort [V]), both at
    the bag's receive times (one clock: header stamps may be simulated or the robot's own time).
    """
    import numpy as np
    from rclpy.serialization import deserialize_message
    from rosbags.rosbag2 import Reader
    from sensor_msgs.msg import JointState

    from hexa_msgs_py import names
    from hexa_msgs_py.convert import msg_to_command, msg_to_joints

    from ..sysid import sweep_from_log

    states, commands = [], {i: [] for i in motors}
    topics = {names.motor_command(i + 1): i for i in motors}
    with Reader(path) as reader:
        for conn, stamp, raw in reader.messages():
            if conn.topic == names.JOINT_STATES:
                msg = deserialize_message(raw, JointState)
                states.append((stamp * 1e-9, msg_to_joints(msg)[0]))
            elif conn.topic in topics:
                i = topics[conn.topic]
                commands[i].append((stamp * 1e-9, msg_to_command(deserialize_message(raw, JointState),
                                                                 names.JOINT_NAMES[i])))
    if not states:
        raise ValueError(f"{path} holds no {names.JOINT_STATES}")
    t_state = np.array([t for t, _ in states])
    angles = np.array([q for _, q in states])
    out = []
    for i in motors:
        if not commands[i]:
            raise ValueError(f"{path} holds no {names.motor_command(i + 1)}")
        t_cmd, v = np.array(commands[i]).T
        out.append(sweep_from_log(i, t_state, angles[:, i], t_cmd, v))
    return out


def _run(args: argparse.Namespace) -> int:
    import numpy as np

    from hexa_description import load_motors
    from hexa_description.motors import write_motors
    from hexa_sim.plant import PlantConfig

    from ..experiments.motor_experiments import identify
    from ..experiments.position_study import StudyConfig
    from ..experiments.report import plot_sysid
    from ..pid import PidParams
    from ..sysid import fit_motor_model, record_sweep

    motors = [m - 1 for m in args.motors]
    study = StudyConfig()
    overrides = {k: getattr(args, k) for k in ("amplitude", "bias", "hold_gain", "f_start", "f_end", "duration")
                 if getattr(args, k) is not None}
    hold = PidParams.from_gains(load_motors().motors[0].pid, rate_hz=1.0 / args.period)
    if args.bag:
        runs = [(s, fit_motor_model(s, input_delay=args.input_delay)) for s in read_bag(args.bag, motors)]
        source = f"bag {args.bag}"
    elif args.source == "ros":
        from hexa_cli._ros import ros_session

        from .topic_io import TopicMotorIO

        chirp = replace(study.assembled, **overrides)
        with ros_session("hexa_sysid") as session:
            io = TopicMotorIO(session, args.period)
            io.wait_ready()
            runs = []
            for i in motors:
                for _ in range(SWEEP_ATTEMPTS):
                    trips = io.watchdog_trips
                    io.begin()
                    commanded = record_sweep(io, i, chirp, hold)
                    io.apply(np.zeros(6))
                    session.spin_for(1.1)  # the last applied voltages, and the bridge's next /diagnostics (1 Hz)
                    if io.watchdog_trips == trips:
                        break
                    print(f"motor {i + 1}: the board's watchdog tripped during the sweep (its motors were off, the "
                          f"log would not say so): sweeping again")
                applied = io.applied_sweep(i)
                sweep = commanded if applied is None else applied
                delay = args.input_delay if applied is None else 0.0
                runs.append((sweep, fit_motor_model(sweep, input_delay=delay)))
                print(f"motor {i + 1}: fitted the " + ("commanded voltages (no applied voltage published)"
                                                        if applied is None else "voltages applied (plant or bridge)"))
        source = "the robot's topics"
    else:
        base = study.unloaded if args.mechanism == "rotors_only" else study.assembled
        runs = identify(PlantConfig(mechanism=args.mechanism, ft_noise_scale=0.0), replace(base, **overrides), hold,
                        args.period, motors)
        source = f"the PyBullet plant ({args.mechanism})"
    print("motor        a        b        c   friction_V  load_V   fit_%   residual_rms_rad")
    for sweep, fit in runs:
        m = fit.model
        print(f"{sweep.motor + 1:5d} {m.a:8.3f} {m.b:8.3f} {m.c:8.3f} {fit.friction:10.3f} {fit.load:7.3f} "
              f"{fit.fit_percent:7.2f} {fit.residual_rms:12.5f}")
    write_motors(args.out, models={s.motor: f.model for s, f in runs},
                 comment=f"identified by `hexa sysid` from {source}: a, b, c of eq. (24) replaced for motors "
                         f"{', '.join(str(s.motor + 1) for s, _ in runs)}")
    print(f"wrote {args.out}")
    if args.plot:
        plot_sysid(args.plot, {source: runs})
        print(f"wrote {args.plot}")
    return 0


def register(sub) -> None:
    parser = sub.add_parser("sysid", help="identify the motors' eq. (24) from sine sweeps", description=__doc__)
    parser.add_argument("--source", choices=("sim", "ros"), default="sim",
                        help="sim: the simulator in-process; ros: sweep through the topics (plant node or bridge)")
    parser.add_argument("--bag", type=Path, help="fit a recorded bag instead of sweeping")
    parser.add_argument("--mechanism", choices=("rotors_only", "hexa"), default="rotors_only",
                        help="--source sim: unloaded motors (default) or the assembled robot")
    parser.add_argument("--motors", type=int, nargs="+", default=[1, 2, 3, 4, 5, 6], choices=range(1, 7),
                        metavar="N", help="motors to identify (1..6)")
    parser.add_argument("--period", type=float, default=0.005, help="sample period [s]")
    parser.add_argument("--input-delay", type=float, default=0.0,
                        help="--bag, or --source ros without an applied-voltage topic: how long after a state its "
                             "command takes effect [s]")
    for name, unit in (("amplitude", "V"), ("bias", "V"), ("hold-gain", "V/rad"), ("f-start", "Hz"),
                       ("f-end", "Hz"), ("duration", "s")):
        parser.add_argument(f"--{name}", type=float, help=f"sweep {name} [{unit}] (default: the study's)")
    parser.add_argument("--out", type=Path, default=Path("identified_motors.yaml"), help="motors file to write")
    parser.add_argument("--plot", type=Path, help="also write a PNG of the fits")
    parser.set_defaults(func=_run)
