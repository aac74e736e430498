"""Shared pieces of the HELICS federation (docs/coupling.md, HELICS).

The federation: one broker, one hydro federate per plant (VSHP.fmu, internal shaft,
vshp.coupling.helics_hydro) and a generator federate (Generator.fmu instances,
vshp.coupling.helics_generator), each in its own process, all on 127.0.0.1 here.

Keys, for plant i: the hydro federate publishes `plant<i>/omega` and `plant<i>/P_m` and
subscribes to `gen<i>/P_g`; the generator federate publishes `gen<i>/P_g` and subscribes
to `plant<i>/omega`.

Timing (Jacobi, as vshp.coupling.common `fmu_pair`): over the step t_k -> t_k + h
each side holds the other's output at t_k. Every federate is uninterruptible and makes
two grants a step:

- at t_k (whole step) it reads its inputs, sets them, and does `doStep(t_k, h)`;
- at t_k + h/2 (half step) it publishes its outputs at t_k + h.

Nothing is published at whole steps and nothing is read at half steps, so the values
read at t_k are exactly those published at t_{k-1} + h/2 (strictly earlier, so HELICS
delivers them before it grants t_k) and never a later one: the result does not depend
on which process runs first. The outputs at t = 0 are published in initializing mode.
"""

import json
import pathlib
import socket
import time

CORE_TYPE = "zmq"
LOOPBACK = "127.0.0.1"


def free_port(host=LOOPBACK, span=2):
    """A port p with p .. p+span-1 free on `host` now. The zmq broker binds p and p+1
    and hands its federates ports from p+5 on, so reserve a block."""
    for _ in range(50):
        with socket.socket() as s:
            s.bind((host, 0))
            port = s.getsockname()[1]
        if port + span >= 65535:
            continue
        ok = True
        for q in range(port + 1, port + span):
            with socket.socket() as s:
                try:
                    s.bind((host, q))
                except OSError:
                    ok = False
                    break
        if ok:
            return port
    raise RuntimeError("no free port pair found")


def core_init_string(broker_address, broker_port, local_interface, timeout_s, local_port=None):
    """The core init string of one federate (one federate per core/process). Without
    `local_port` the broker assigns the federate's receive port (with zmq: from a few
    ports above the broker's own on)."""
    s = (f"--federates=1 --broker_address={broker_address} --brokerport={broker_port} "
         f"--local_interface={local_interface} --timeout={timeout_s}s")
    return s + (f" --localport={local_port}" if local_port else "")


def make_federate(name, args, h_half):
    """A value federate: zmq core, uninterruptible, grants on multiples of h/2."""
    import helics as h

    fi = h.helicsCreateFederateInfo()
    h.helicsFederateInfoSetCoreName(fi, f"{name}_core")
    h.helicsFederateInfoSetCoreTypeFromString(fi, CORE_TYPE)
    h.helicsFederateInfoSetCoreInitString(
        fi, core_init_string(args.broker_address, args.broker_port, args.local_interface,
                             args.timeout, args.local_port))
    h.helicsFederateInfoSetFlagOption(fi, h.HELICS_FLAG_UNINTERRUPTIBLE, True)
    h.helicsFederateInfoSetTimeProperty(fi, h.HELICS_PROPERTY_TIME_PERIOD, h_half)
    h.helicsFederateInfoSetIntegerProperty(fi, h.HELICS_PROPERTY_INT_LOG_LEVEL,
                                           h.HELICS_LOG_LEVEL_ERROR)
    fed = h.helicsCreateValueFederate(name, fi)
    h.helicsFederateInfoFree(fi)
    return fed


def request(fed, t, what):
    """requestTime(t); the grant must be t (uninterruptible federates)."""
    import helics as h

    granted = h.helicsFederateRequestTime(fed, t)
    if abs(granted - t) > 1e-9:
        raise RuntimeError(f"{what}: requested {t!r}, granted {granted!r}")
    return granted


def close_federate(fed):
    import helics as h

    try:
        h.helicsFederateDisconnect(fed)
    finally:
        h.helicsFederateFree(fed)
        h.helicsCloseLibrary()


def add_common_args(parser):
    parser.add_argument("--broker-address", default=LOOPBACK,
                        help="address of the broker (default 127.0.0.1)")
    parser.add_argument("--broker-port", type=int, required=True)
    parser.add_argument("--local-interface", default=LOOPBACK,
                        help="interface this federate listens on (default 127.0.0.1)")
    parser.add_argument("--local-port", type=int, default=None,
                        help="this federate's receive port (default: assigned by the broker)")
    parser.add_argument("--dt", type=float, default=0.01, help="communication step (s)")
    parser.add_argument("--t-end", type=float, default=60.0, help="stop time (s)")
    parser.add_argument("--timeout", type=float, default=60.0,
                        help="HELICS network timeout (s)")
    parser.add_argument("--out", required=True, help="JSON file for the trajectory and timings")


class Clock:
    """Wall-clock marks of one federate, in time.time() seconds (comparable
    across processes on one machine)."""

    def __init__(self):
        self.marks = {"process_start": time.time()}

    def mark(self, name):
        self.marks[name] = time.time()


def write_result(path, payload):
    tmp = pathlib.Path(str(path) + ".tmp")
    tmp.write_text(json.dumps(payload))
    tmp.replace(path)
