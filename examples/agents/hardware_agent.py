#!/usr/bin/env python3
"""A flexteam hardware agent in Python: the bridge between one robot's coordinator and its robot.

This one drives a robot of flexteam's *virtual cell* (the simulator in wall-clock time), so
it can be run and tested without hardware. It does exactly what flexteam's own agent does
(`flexteam agent hardware --virtual-cell`, crates/flexteam-zenoh/src/hardware_bridge.rs):

- it reads the coordinator's commands on  flexteam/<cell>/robot/<robot>/command
  and passes each to the virtual robot on  flexteam/<cell>/virtual/robot/<robot>/do;
- it passes the virtual robot's answers      flexteam/<cell>/virtual/robot/<robot>/done
  on to the coordinator on                  flexteam/<cell>/robot/<robot>/result;
- it passes the virtual camera's images     flexteam/<cell>/virtual/robot/<robot>/image
  on to perception on                       flexteam/<cell>/robot/<robot>/image;
- it declares the liveliness token          flexteam/<cell>/alive/hardware/<robot>
  once it reaches the virtual cell and a perception agent: the coordinator waits for
  the token, and notices when it goes;
- it exits when an operator stops the cell  (a Stop on flexteam/<cell>/control), once the
  operation in progress, if any, has ended and its result is passed on: it forwards no
  new command meanwhile, and waits at most STOP_MOTION_PATIENCE for that result.

To drive a real robot, keep everything but the forwarding: where this agent forwards a
command, carry it out on your robot and publish the answer yourself (see the comments in
`carry_out` below). docs/agent-protocol.md describes every message.

Run it against a cell whose `[virtual]` section says `hardware = "external"`, after or
before `flexteam run` (it keeps trying to connect):

    python3 examples/agents/hardware_agent.py --cell-name default --robot r1 \
        --connect tcp/127.0.0.1:7447

Needs `pip install eclipse-zenoh==1.10.2` (the Zenoh release flexteam is built with).
"""

import argparse
import json
import queue
import re
import sys
import time

import zenoh

# Every message carries it in its "v" field; a message of another version is refused,
# never guessed at: a robot must not act on a command it half understood.
PROTOCOL_VERSION = 1

# Cell and robot names are single key-expression chunks (flexteam checks the same).
NAME = re.compile(r"^[A-Za-z0-9_.-]+$")

# After a stop, how long the operation in progress is waited for (wall-clock seconds): the
# coordinator waits as long for its result (crates/flexteam-zenoh/src/coordinator.rs), so
# an agent that gave up earlier would leave the operation's outcome unknown in the journal.
STOP_MOTION_PATIENCE = 60.0


def log(message):
    print(f"hardware_agent.py: {message}", file=sys.stderr, flush=True)


class Keys:
    """The key expressions of one robot of one cell (crates/flexteam-protocol/src/keys.rs)."""

    def __init__(self, cell, robot):
        base = f"flexteam/{cell}"
        self.command = f"{base}/robot/{robot}/command"
        self.result = f"{base}/robot/{robot}/result"
        self.image = f"{base}/robot/{robot}/image"
        self.control = f"{base}/control"
        self.alive = f"{base}/alive/hardware/{robot}"
        self.perception_alive = f"{base}/alive/perception/*"
        # The virtual cell's robot controller and camera: a real robot has its own
        # interfaces here (a vendor SDK, a socket, ROS) instead.
        self.virtual_do = f"{base}/virtual/robot/{robot}/do"
        self.virtual_done = f"{base}/virtual/robot/{robot}/done"
        self.virtual_image = f"{base}/virtual/robot/{robot}/image"
        self.virtual_cell_alive = f"{base}/alive/cell/virtual"


def read(payload, kind, fields):
    """The message in `payload` as a dict, or None (and a log line) if it is not one of
    this protocol version with the given top-level fields."""
    try:
        message = json.loads(payload)
    except (UnicodeDecodeError, json.JSONDecodeError) as e:
        log(f"dropped a {kind} that is not JSON: {e}")
        return None
    if not isinstance(message, dict):
        log(f"dropped a {kind} that is not a JSON object")
        return None
    if message.get("v") != PROTOCOL_VERSION:
        log(f"dropped a {kind} of protocol version {message.get('v')!r} (this agent speaks {PROTOCOL_VERSION})")
        return None
    missing = [f for f in fields if f not in message]
    if missing:
        log(f"dropped a {kind} without {', '.join(missing)}")
        return None
    return message


def zenoh_config(connect, listen, config_file):
    """Peer mode, no multicast scouting, the cell's endpoints: the settings every flexteam
    agent uses (crates/flexteam-zenoh/src/bus.rs), over the cell's Zenoh file if any."""
    # A cell with TLS or access control hands every agent its Zenoh file: certificates
    # and rules come from it, the settings below still apply.
    config = zenoh.Config.from_file(config_file) if config_file else zenoh.Config()
    config.insert_json5("mode", '"peer"')
    # Multicast scouting would answer on every network interface.
    config.insert_json5("scouting/multicast/enabled", "false")
    config.insert_json5("listen/endpoints", json.dumps(listen))
    config.insert_json5("connect/endpoints", json.dumps(connect))
    # Keep trying to reach the cell: this agent may start before `flexteam run`.
    config.insert_json5("connect/timeout_ms", "{ peer: -1 }")
    config.insert_json5("connect/exit_on_failure", "{ peer: false }")
    # Peers declare this agent gone 3 s after it stops answering (Zenoh's default is 10 s).
    config.insert_json5("transport/link/tx/lease", "3000")
    config.insert_json5("adminspace/enabled", "false")
    return config


def put(session, key, payload, attachment=None):
    """Publishes one protocol message. A full send queue makes it wait rather than drop
    the message (Zenoh's default): a lost result or image would leave the coordinator
    waiting for it."""
    session.put(key, payload, attachment=attachment, congestion_control=zenoh.CongestionControl.BLOCK)


def carry_out(session, keys, command):
    """Has the robot carry out one command (already checked by `read`).

    Here the robot is the virtual cell's, so the command is passed on unchanged and its
    answer arrives later on `virtual/robot/<robot>/done` (see `main`). A real robot's
    agent does the work here instead and publishes, on `keys.result`, one result

        {"v": 1, "session": command["session"], "seq": command["seq"], "robot": <robot>,
         "t": <cell time, seconds>, "outcome": {"kind": ...}}

    per command (repeating its session and seq), according to command["action"]["kind"]:

    - "sense": move the camera over action["camera"] (x, y in metres, robot base frame),
      capture, and publish the image on `keys.image`: the payload is width x height x 3
      bytes of RGB8, row by row from the top, and the attachment an ImageHeader
          {"v": 1, "session", "seq", "robot", "t", "camera": {"x", "y"},
           "width", "height", "positions": action["positions"]}
      then answer {"kind": "captured", "camera": {"x", "y"}}.
    - "execute": carry out action["steps"] in order; each step is
          {"kind": "take"|"put", "position", "at": {"x", "y"}, "object"}  or
          {"kind": "process", "position", "at": {"x", "y"}, "process"};
      answer {"kind": "done"}, or {"kind": "failed", "reason": "..."} with the gripper
      empty (nothing to grasp, the object slipped).
    - "wait": stay still for at most action["max_s"] seconds (earlier if the robot can
      tell the table changed), then answer {"kind": "woke"}.

    A command the robot will not carry out (out of reach, paused) is answered with
    {"kind": "refused", "reason": "..."} and nothing moves.

    The coordinator publishes a command again when it has gone 2 s unanswered (same
    session and seq): ignore a repeat of the command in progress, and answer a repeat of
    one already answered with the same result (and image) again, never a second motion.
    The virtual cell does that itself, so this agent passes repeats on too.
    """
    put(session, keys.virtual_do, json.dumps(command).encode())


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cell-name", required=True, help="the cell file's `name`")
    parser.add_argument("--robot", required=True, help="the robot this agent drives, one of the cell's `robots`")
    parser.add_argument(
        "--connect",
        action="append",
        metavar="ENDPOINT",
        help="where the cell's agents meet, the cell file's [network] connect (repeatable; default tcp/127.0.0.1:7447)",
    )
    parser.add_argument(
        "--listen",
        action="append",
        metavar="ENDPOINT",
        help="where this agent listens for its peers, the cell file's [network] peer_listen (repeatable; default tcp/127.0.0.1:0)",
    )
    parser.add_argument(
        "--zenoh-config",
        metavar="FILE.json5",
        help="the cell file's [network] zenoh_config (TLS certificates, access control)",
    )
    args = parser.parse_args()
    for what, name in (("cell name", args.cell_name), ("robot", args.robot)):
        if not NAME.match(name):
            parser.error(f"{what} {name!r}: use only letters, digits, '-', '_' and '.'")
    keys = Keys(args.cell_name, args.robot)
    try:
        config = zenoh_config(
            args.connect or ["tcp/127.0.0.1:7447"], args.listen or ["tcp/127.0.0.1:0"], args.zenoh_config
        )
        session = zenoh.open(config)
    except zenoh.ZError as e:
        # A bad endpoint, an unreadable Zenoh file, a port in use: say so, no traceback.
        log(f"cannot open the Zenoh session: {e}")
        return 2

    # Zenoh calls these from its own threads; one queue makes the agent a plain loop that
    # handles one message at a time, in the order they arrived.
    inbox = queue.Queue()

    def deliver(tag):
        def callback(sample):
            attachment = sample.attachment.to_bytes() if sample.attachment is not None else None
            inbox.put((tag, sample.payload.to_bytes(), attachment))

        return callback

    def deliver_liveliness(sample):
        inbox.put(("peer", str(sample.key_expr), sample.kind == zenoh.SampleKind.PUT))

    subscribers = [
        session.declare_subscriber(key, deliver(tag))
        for key, tag in (
            (keys.command, "command"),
            (keys.virtual_done, "done"),
            (keys.virtual_image, "image"),
            (keys.control, "control"),
        )
    ]
    # The agent declares itself alive only once it reaches the robot (here the virtual
    # cell's controller) and a perception agent: the coordinator sends its first command
    # as soon as it sees the token, and Zenoh delivers a message only to the peers this
    # agent is linked to already, so a command forwarded earlier could be lost.
    subscribers += [
        session.liveliness().declare_subscriber(key, deliver_liveliness, history=True)
        for key in (keys.virtual_cell_alive, keys.perception_alive)
    ]
    reachable = set()
    alive = None
    log(f"robot {args.robot} of cell {args.cell_name}: waiting for the virtual cell and a perception agent")
    passed_on = {"command": 0, "done": 0, "image": 0}
    # The operation passed on and not yet answered, as (session, seq) and its id: a stop
    # waits for its result.
    executing = None
    # When the operator's stop came, while an operation was in progress.
    stopping = None

    try:
        while True:
            if stopping is not None:
                if executing is None:
                    break
                if time.monotonic() - stopping > STOP_MOTION_PATIENCE:
                    log(f"operation {executing[2]} did not end within {STOP_MOTION_PATIENCE:.0f} s of the stop: exiting without its result")
                    break
                # The robot (here the virtual cell) gone: no result can come any more.
                if keys.virtual_cell_alive not in reachable:
                    log(f"the virtual cell ended before operation {executing[2]} did: exiting without its result")
                    break
            try:
                tag, payload, attachment = inbox.get(timeout=0.2)
            except queue.Empty:
                continue
            if tag == "peer":
                key, up = payload, attachment
                if up:
                    reachable.add(key)
                else:
                    reachable.discard(key)
                perception = any(k.startswith(keys.perception_alive[:-1]) for k in reachable)
                if alive is None and keys.virtual_cell_alive in reachable and perception:
                    alive = session.liveliness().declare_token(keys.alive)
                    log(f"hardware agent of robot {args.robot} in cell {args.cell_name} is up")
            # Each message is read before it is passed on: a garbled command must not
            # reach the robot, and a garbled answer must not reach the coordinator.
            elif tag == "command":
                # Stopped: nothing new for the robot.
                if stopping is not None:
                    continue
                command = read(payload, "command", ("session", "seq", "action"))
                if command is None:
                    continue
                action = command["action"]
                if not isinstance(action, dict) or action.get("kind") not in ("sense", "execute", "wait"):
                    log(f"dropped a command with an unknown action: {action!r}")
                    continue
                # Only an operation is waited for on a stop: a look or a wait may end at once.
                executing = (
                    (command["session"], command["seq"], action.get("op")) if action["kind"] == "execute" else None
                )
                carry_out(session, keys, command)
                passed_on["command"] += 1
            elif tag == "done":
                # Only for the virtual cell: a real robot's agent publishes its results itself.
                result = read(payload, "result of the virtual cell", ("session", "seq", "robot", "t", "outcome"))
                if result is not None:
                    put(session, keys.result, payload)
                    passed_on["done"] += 1
                    if executing is not None and executing[:2] == (result["session"], result["seq"]):
                        if stopping is not None:
                            log(f"operation {executing[2]} ended and its result is passed on: exiting")
                        executing = None
            elif tag == "image":
                # Only for the virtual cell: a real robot's agent publishes its own images.
                if attachment is None:
                    log("dropped an image without its header (attachment)")
                    continue
                header = read(attachment, "image header", ("session", "seq", "width", "height", "camera", "positions"))
                if header is None:
                    continue
                width, height = header["width"], header["height"]
                if not (isinstance(width, int) and isinstance(height, int)):
                    log(f"dropped an image whose header gives its size as {width!r} x {height!r}")
                    continue
                expected = width * height * 3
                if len(payload) != expected:
                    log(f"dropped an image of {len(payload)} bytes for {width}x{height} RGB8 ({expected} expected)")
                    continue
                put(session, keys.image, payload, attachment)
                passed_on["image"] += 1
            elif tag == "control":
                control = read(payload, "control message", ("command",))
                if (
                    control is not None
                    and isinstance(control["command"], dict)
                    and control["command"].get("kind") == "stop"
                    and stopping is None
                ):
                    # The robot finishes the operation in progress and the coordinator hears
                    # how it ended: leaving at once kept it `executing` in the run's journal.
                    if executing is None:
                        log("stopped by the operator")
                        break
                    log(f"stopped by the operator: letting the robot finish operation {executing[2]} first")
                    stopping = time.monotonic()
    except KeyboardInterrupt:
        log("interrupted")
    finally:
        log(f"passed on {passed_on['command']} commands, {passed_on['done']} results and {passed_on['image']} images")
        # Closing the session withdraws the token at once, so the coordinator hears of it
        # now rather than when the link times out; and only after what is still queued (the
        # last result) has gone out. Undeclared first, the token went ahead of that result,
        # as Zenoh sends declarations at a higher priority than data: the coordinator saw
        # the agent gone, and counted an operation finished after a stop as unknown.
        session.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
