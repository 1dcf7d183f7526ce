#!/usr/bin/env python3
"""The one JSON line of scripts/soak_udp.sh, from the two ends' summary.json
and the relay's figures, and the checks behind its verdict.

Accounting, per direction (sender -> relay -> receiver), where every fault is
one datagram's only fault:
  sender.sent == relay.received                    (loopback loses nothing)
  receiver.received == relay.forwarded             (received - unready - dropped
                                                    + duplicated)
  receiver.accepted + refused + unconfirmed == receiver.received
                                                   (the gate's bookkeeping)
  relay.foreign == relay.send_failed == 0          (no stranger, no lost send)
  receiver.refused.checksum == relay.corrupted     (a flipped bit after the header;
                                                    within 1, in the last 50 ms)
  no refusal for any other cause of tampering (source, size, magic, version,
  unauthenticated, type, tag, not_finite, implausible)
  receiver.refused.sequence >= relay.duplicated + relay.reordered - allowance
  receiver.refused.sequence + stale <= relay.duplicated + relay.reordered
                                       + relay.delayed + allowance
                                       + restarts * 0.5 s * rate (what queued
                                       while a restarted end was down)
  receiver.unconfirmed <= (silences + 1) * 0.5 s * rate
                                       (each handshake, after every silence and
                                       at the start, takes at most 0.5 s)
The last two are bounds, not equalities: a datagram delayed across a silence
may be refused as stale or go through, and which depends on timing.
where the allowance is what a silence (a delay spike, the restart) makes
unjudgeable: the datagrams of the last 0.1 s before each silence, whose
successor or original may be refused as stale after it. The two ends stop one
after the other, and each takes its figures as it stops: the datagrams of the
last 50 ms may reach the relay and not the receiver's figures, so the first
two rules hold within that (10 states, 15 commands). On a loaded machine the
end that stops last may go on sending for longer: what the relay forwards to
an end that has stopped reaches no socket, and the kernel counts it (Udp
NoPorts, machine-wide, --closed-port: the delta over the soak). The rules on
what reached the receiver (received, refused by checksum) allow that many more.
"""
import argparse
import json
import sys

TAMPERING = ["source", "size", "magic", "version", "unauthenticated", "type", "tag",
             "not_finite", "implausible"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("serve")
    ap.add_argument("robot")
    ap.add_argument("chaos")
    ap.add_argument("--wall", type=float, required=True)
    ap.add_argument("--serve-status", type=int, required=True)
    ap.add_argument("--robot-status", type=int, required=True)
    ap.add_argument("--authenticated", type=int, required=True)
    ap.add_argument("--closed-port", type=int, default=0,
                    help="datagrams the kernel got for closed ports during the soak")
    a = ap.parse_args()
    serve = json.load(open(a.serve))
    robot = json.load(open(a.robot))
    chaos = json.load(open(a.chaos))
    sl, rl = serve["link"], robot["link"]
    problems = []

    def check(ok, what):
        if not ok:
            problems.append(what)

    # Datagrams per silence that may be refused as stale instead of as what
    # their fault made them (the ~0.1 s before each spike and the restart).
    silences = chaos["spikes"] + rl["restarts"]
    for name, sender, receiver, relay, rate in (
            ("states", rl, sl, chaos["states"], 200.0),
            ("commands", sl, rl, chaos["commands"], 300.0)):
        allowance = silences * int(0.1 * rate)
        tail = int(0.05 * rate)
        refused = receiver["refused"]
        check(0 <= relay["received"] - sender["sent"] <= tail,
              f"{name}: sent {sender['sent']}, relayed {relay['received']}")
        closed = max(a.closed_port, 0)
        check(0 <= relay["forwarded"] - receiver["received"] <= tail + closed,
              f"{name}: received {receiver['received']}, forwarded {relay['forwarded']}")
        total = receiver["accepted"] + receiver["refused_total"] + receiver["unconfirmed"]
        check(total == receiver["received"],
              f"{name}: accepted + refused + unconfirmed = {total} != received "
              f"{receiver['received']}")
        check(relay["foreign"] == 0 and relay["send_failed"] == 0,
              f"{name}: {relay['foreign']} datagrams from strangers, {relay['send_failed']} "
              f"sends failed at the relay")
        handshakes = (silences + 1) * int(0.5 * rate)
        check(receiver["unconfirmed"] <= handshakes,
              f"{name}: {receiver['unconfirmed']} unconfirmed > {handshakes} "
              f"({silences + 1} handshakes of at most 0.5 s)")
        # A corrupted datagram that a restarted end dropped undecoded counts as stale.
        check(0 <= relay["corrupted"] - refused["checksum"] <= 1 + refused["stale"] + closed,
              f"{name}: {refused['checksum']} refused by checksum != {relay['corrupted']} corrupted")
        for cause in TAMPERING:
            check(refused[cause] == 0, f"{name}: {refused[cause]} refused as {cause}")
        late = relay["duplicated"] + relay["reordered"]
        check(refused["sequence"] >= late - allowance,
              f"{name}: {refused['sequence']} refused by sequence < {late} duplicated or "
              f"reordered (allowance {allowance})")
        # A restarted end drops what queued while it was down (0.5 s), as stale.
        dropped_at_restart = rl["restarts"] * int(0.5 * rate)
        check(refused["sequence"] + refused["stale"] <=
              late + relay["delayed"] + allowance + dropped_at_restart,
              f"{name}: {refused['sequence'] + refused['stale']} refused by sequence or stale > "
              f"{late + relay['delayed']} duplicated, reordered or delayed (allowance {allowance})")
    check(sl["unsafe_commands"] == 0, f"{sl['unsafe_commands']} unsafe commands")
    check(bool(serve["mission_completed"]), "the serve end did not complete the mission: " +
          serve.get("reason", ""))
    check(bool(robot["mission_completed"]), "the robot end did not reach every goal: " +
          robot.get("reason", ""))
    check(rl["restarts"] == 1, f"{rl['restarts']} restarts instead of 1")
    check(robot["collisions"] == 0, f"{robot['collisions']} collisions")
    check(a.serve_status == 0, f"serve exited with {a.serve_status}")
    check(a.robot_status == 0, f"robot exited with {a.robot_status}")

    def end(link):
        return {"sent": link["sent"], "received": link["received"], "accepted": link["accepted"],
                "unconfirmed": link["unconfirmed"], "timeouts": link["timeouts"],
                "refused": {k: v for k, v in link["refused"].items() if v},
                "refused_total": link["refused_total"]}

    def faults(relay):
        return {k: relay[k] for k in ("dropped", "duplicated", "reordered", "reorder_unpaired",
                                      "corrupted", "delayed")}

    line = {
        "soak_s": round(a.wall, 1),
        "authenticated": bool(a.authenticated),
        "seed": chaos["seed"],
        "serve": end(sl),
        "robot": end(rl),
        "injected": {"states": faults(chaos["states"]), "commands": faults(chaos["commands"]),
                     "delay_spikes": chaos["spikes"], "spike_length_s": chaos["spike_length_s"],
                     "peer_restarts": rl["restarts"]},
        "not_listening_yet": {"states": chaos["states"]["unready"],
                              "commands": chaos["commands"]["unready"]},
        "stop_commands": sl["stop_commands"],
        "unsafe_commands": sl["unsafe_commands"],
        "mission_completed": bool(serve["mission_completed"]) and bool(robot["mission_completed"]),
        "goals_reached": robot["goals_reached"],
        "goals": len(robot["goals"]) if isinstance(robot["goals"], list) else robot["goals"],
        "distance_m": round(robot["distance_travelled_m"], 2),
        "collisions": robot["collisions"],
        "reactive_missed_deadlines": serve["reactive_missed_deadlines"],
        "reactive_late_stops": serve["reactive_late_stops"],
        "closed_port": a.closed_port,
        "accounted": not problems,
    }
    print(json.dumps(line, separators=(",", ":")))
    for p in problems:
        print("soak: " + p, file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
