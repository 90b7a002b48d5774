"""Motions beyond gait for the synthetic figure, as key poses.

Animators capture floor work, rolls, stunts and fights, not only gait. Each motion here is a list
of key poses after the T-pose: the whole body's turn (yaw about the vertical, pitch about the
lateral axis, bank about the forward axis, spin about the body's own long axis, applied in that
order), where the pelvis is over the floor, a lift off the floor (jumps) and the joints' angles
(flexion about X, abduction about Y, twist about Z, in the figure's conventions: see
mocaplabel.synthetic). Between two keys every value eases from one to the next (smoothstep), so
the motion is smooth (C1) and fast where the keys are close: a punch's keys 80 ms apart move the
hand at about 10 m/s. A motion repeats until the take ends; the figure stands on whatever of it is
lowest (soles, knees, hands, back), which the placement finds per frame.

MOTIONS names them; ``keys(name, rng)`` builds one (the fight's sequence of blows and the
returns of "away" vary by the generator).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

MOTIONS = ("floor", "roll", "cartwheel", "spin_jump", "kneel", "handstand", "fight", "away")
TAU = 2.0 * np.pi
JOINTS = tuple(f"{part}_{side}" for side in "rl" for part in ("thigh", "shank", "foot", "upperarm", "forearm",
                                                                 "hand")) + ("torso", "head")


@dataclass(frozen=True)
class Key:
    """One key pose. t: seconds after the T-pose; turn: (yaw, pitch, bank, spin) radians; at:
    (x, y) metres of the pelvis over the floor at body scale 1; lift: metres above the floor;
    pose: joint -> (flex, abduct, twist) radians (absent: 0); hidden: the body is out of the
    capture volume from this key to the next."""

    t: float
    turn: tuple = (0.0, 0.0, 0.0, 0.0)
    at: tuple = (0.0, 0.0)
    lift: float = 0.0
    pose: dict = field(default_factory=dict)
    hidden: bool = False


def mirrored(right: dict) -> dict:
    """A pose given for the right side, the left the same in mirror (abduction and twist flip)."""
    out = dict(right)
    for name, (fx, ab, tw) in right.items():
        if name.endswith("_r"):
            out[name[:-2] + "_l"] = (fx, -ab, -tw)
    return out


ARMS_DOWN = {"upperarm_r": (0.0, 1.45, 0.0), "forearm_r": (0.0, 0.0, 0.15)}
STAND = mirrored(ARMS_DOWN)
ARMS_UP = mirrored({"upperarm_r": (0.0, -1.45, 0.0)})
CROUCH = mirrored({"thigh_r": (1.1, 0.0, 0.0), "shank_r": (-1.6, 0.0, 0.0), "foot_r": (0.5, 0.0, 0.0),
                   "upperarm_r": (0.0, 0.9, 1.0), "forearm_r": (0.0, 0.0, 1.0), "torso": (0.5, 0.0, 0.0)})
TUCK = mirrored({"thigh_r": (2.2, 0.0, 0.0), "shank_r": (-2.3, 0.0, 0.0), "foot_r": (0.3, 0.0, 0.0),
                 "upperarm_r": (0.0, 1.0, 1.3), "forearm_r": (0.0, 0.0, 1.6), "torso": (0.6, 0.0, 0.0),
                 "head": (0.5, 0.0, 0.0)})
KNEEL = mirrored({"shank_r": (-1.57, 0.0, 0.0), "foot_r": (-0.6, 0.0, 0.0), **ARMS_DOWN})
# On hands and knees once the body is pitched face down: thighs and upper arms point at the floor.
ALL_FOURS = mirrored({"thigh_r": (1.57, 0.0, 0.0), "shank_r": (-1.57, 0.0, 0.0), "foot_r": (-0.5, 0.0, 0.0),
                      "upperarm_r": (1.57, 1.57, 0.0), "head": (-0.5, 0.0, 0.0)})
GUARD = mirrored({"thigh_r": (0.25, 0.1, 0.0), "shank_r": (-0.4, 0.0, 0.0), "upperarm_r": (0.0, 0.9, 0.6),
                  "forearm_r": (0.0, 0.0, 2.6), "torso": (0.15, 0.0, 0.0)})
FACE_UP, FACE_DOWN = np.pi / 2, -np.pi / 2  # body pitch lying on the back, on the front


def _with(pose: dict, **joints) -> dict:
    return {**pose, **joints}


def _floor():
    lying = mirrored({"upperarm_r": (0.0, 0.6, 0.0)})
    keys = [Key(0.0, pose=STAND), Key(1.0, pose=KNEEL), Key(1.8, turn=(0, FACE_UP, 0, 0), at=(0, -0.4), pose=lying),
            Key(3.0, turn=(0, FACE_UP, 0, 0), at=(0, -0.4), pose=lying),
            # rolling over twice along the floor, sideways
            Key(4.0, turn=(0, FACE_UP, 0, np.pi), at=(0.3, -0.4), pose=lying),
            Key(5.0, turn=(0, FACE_UP, 0, TAU), at=(0.6, -0.4), pose=lying),
            Key(6.0, turn=(0, FACE_UP, 0, TAU + np.pi), at=(0.9, -0.4), pose=lying),
            Key(7.0, turn=(0, FACE_DOWN, 0, TAU), at=(0.9, -0.2), pose=ALL_FOURS)]
    # crawling forward: diagonal limbs swing together
    t, y = 7.0, -0.2
    for step in range(6):
        t, y = t + 0.45, y + 0.15
        sign = 1.0 if step % 2 == 0 else -1.0
        swing = mirrored(ALL_FOURS)
        swing = _with(swing, thigh_r=(1.57 + 0.35 * sign, 0.0, 0.0), thigh_l=(1.57 - 0.35 * sign, 0.0, 0.0),
                      upperarm_r=(1.57 - 0.35 * sign, 1.57, 0.0), upperarm_l=(1.57 + 0.35 * sign, -1.57, 0.0))
        keys.append(Key(t, turn=(0, FACE_DOWN, 0, TAU), at=(0.9, y), pose=swing))
    keys += [Key(t + 0.6, turn=(0, FACE_DOWN, 0, TAU), at=(0.9, y), pose=ALL_FOURS),
             Key(t + 1.6, turn=(0, 0, 0, TAU), at=(0.9, y + 0.3), pose=KNEEL),
             Key(t + 2.6, turn=(0, 0, 0, TAU), at=(0.9, y + 0.3), pose=STAND)]
    return keys


def _roll():
    return [Key(0.0, pose=STAND), Key(0.8, pose=CROUCH), Key(1.2, turn=(0, -1.2, 0, 0), at=(0, 0.4), pose=TUCK),
            Key(1.7, turn=(0, -np.pi, 0, 0), at=(0, 0.9), pose=TUCK),
            Key(2.2, turn=(0, -TAU + 0.6, 0, 0), at=(0, 1.4), pose=TUCK),
            Key(2.6, turn=(0, -TAU, 0, 0), at=(0, 1.6), pose=CROUCH),
            Key(3.4, turn=(0, -TAU, 0, 0), at=(0, 1.6), pose=STAND)]


def _cartwheel():
    star = _with(ARMS_UP, thigh_r=(0.0, -0.55, 0.0), thigh_l=(0.0, 0.55, 0.0))
    return [Key(0.0, pose=STAND), Key(0.7, pose=star), Key(1.1, turn=(0, 0, np.pi / 2, 0), at=(0.5, 0), pose=star),
            Key(1.5, turn=(0, 0, np.pi, 0), at=(1.0, 0), pose=star),
            Key(1.9, turn=(0, 0, 1.5 * np.pi, 0), at=(1.5, 0), pose=star),
            Key(2.3, turn=(0, 0, TAU, 0), at=(2.0, 0), pose=star),
            Key(3.0, turn=(0, 0, TAU, 0), at=(2.0, 0), pose=STAND)]


def _spin_jump():
    air = mirrored({"upperarm_r": (0.0, 0.3, 0.0), "forearm_r": (0.0, 0.0, 1.2)})
    return [Key(0.0, pose=STAND), Key(0.6, pose=CROUCH), Key(0.85, turn=(0.3, 0, 0, 0), lift=0.05, pose=air),
            Key(1.1, turn=(np.pi, 0, 0, 0), lift=0.4, pose=air),
            Key(1.35, turn=(TAU - 0.3, 0, 0, 0), lift=0.05, pose=air),
            Key(1.55, turn=(TAU, 0, 0, 0), pose=CROUCH), Key(2.3, turn=(TAU, 0, 0, 0), pose=STAND)]


def _kneel():
    one_knee = _with(STAND, thigh_l=(1.5, 0.0, 0.0), shank_l=(-1.5, 0.0, 0.0), shank_r=(-1.57, 0.0, 0.0),
                     foot_r=(-0.6, 0.0, 0.0))
    on_heels = mirrored({"thigh_r": (0.4, 0.0, 0.0), "shank_r": (-2.7, 0.0, 0.0), "foot_r": (-1.2, 0.0, 0.0),
                         "upperarm_r": (0.4, 1.3, 0.0), "torso": (0.2, 0.0, 0.0)})
    return [Key(0.0, pose=STAND), Key(1.0, pose=one_knee), Key(2.0, pose=one_knee), Key(2.8, pose=KNEEL),
            Key(3.8, pose=on_heels), Key(4.8, pose=on_heels), Key(5.6, pose=KNEEL), Key(6.6, pose=STAND)]


def _handstand():
    bent = _with(ARMS_UP, thigh_r=(1.2, 0.0, 0.0))
    straight = _with(ARMS_UP, thigh_r=(0.0, 0.0, 0.0), foot_r=(-0.5, 0.0, 0.0), foot_l=(-0.5, 0.0, 0.0))
    return [Key(0.0, pose=STAND), Key(0.7, pose=ARMS_UP), Key(1.3, turn=(0, -np.pi / 2, 0, 0), at=(0, 0.6), pose=bent),
            Key(1.9, turn=(0, -np.pi, 0, 0), at=(0, 0.9), pose=straight),
            Key(3.9, turn=(0, -np.pi, 0, 0), at=(0, 0.9), pose=straight),
            Key(4.6, turn=(0, -np.pi / 2, 0, 0), at=(0, 0.6), pose=bent), Key(5.3, pose=ARMS_UP),
            Key(6.0, pose=STAND)]


def _fight(rng):
    """A sequence of blows: punches (the arm straightened forward in 65 ms), kicks, turns."""
    keys = [Key(0.0, pose=STAND), Key(0.6, pose=GUARD)]
    t, yaw = 0.6, 0.0
    for _ in range(14):
        if keys[-1].t < t:  # on guard until the next blow, which then starts at full speed
            keys.append(Key(t, turn=(yaw, 0, 0, 0), pose=GUARD))
        blow = rng.choice(["jab_r", "jab_l", "hook_r", "kick_r", "kick_l", "turn"])
        side = blow[-1]
        sign = 1.0 if side == "r" else -1.0
        if blow.startswith("jab"):
            hit = _with(GUARD, **{f"upperarm_{side}": (0.0, sign * 0.15, sign * 1.5), f"forearm_{side}": (0, 0, 0.0)})
            keys += [Key(t + 0.08, turn=(yaw, 0, 0, 0), pose=hit), Key(t + 0.24, turn=(yaw, 0, 0, 0), pose=GUARD)]
            t += 0.24 + rng.uniform(0.1, 0.4)
        elif blow.startswith("hook"):
            hit = _with(GUARD, upperarm_r=(0.0, 0.2, 1.0), forearm_r=(0.0, 0.0, 1.4), torso=(0.1, 0.0, -0.6))
            keys += [Key(t + 0.09, turn=(yaw, 0, 0, 0), pose=hit), Key(t + 0.3, turn=(yaw, 0, 0, 0), pose=GUARD)]
            t += 0.3 + rng.uniform(0.1, 0.4)
        elif blow.startswith("kick"):
            up = _with(GUARD, **{f"thigh_{side}": (1.4, 0.0, 0.0), f"shank_{side}": (-1.5, 0.0, 0.0)})
            out = _with(GUARD, **{f"thigh_{side}": (1.5, 0.0, 0.0), f"shank_{side}": (-0.1, 0.0, 0.0)})
            keys += [Key(t + 0.15, turn=(yaw, 0, 0, 0), pose=up), Key(t + 0.25, turn=(yaw, 0, 0, 0), pose=out),
                     Key(t + 0.4, turn=(yaw, 0, 0, 0), pose=up), Key(t + 0.6, turn=(yaw, 0, 0, 0), pose=GUARD)]
            t += 0.6 + rng.uniform(0.1, 0.4)
        else:
            yaw += rng.choice([-1.0, 1.0]) * rng.uniform(0.8, 2.5)
            keys.append(Key(t + 0.35, turn=(yaw, 0, 0, 0), pose=GUARD))
            t += 0.35 + rng.uniform(0.1, 0.3)
    keys.append(Key(t + 0.6, turn=(yaw, 0, 0, 0), pose=STAND))
    return keys


def _away(rng):
    """Standing and kneeling, then out of the volume for 1-10 s, back elsewhere in another pose."""
    gone = rng.uniform(1.0, 10.0)
    yaw = rng.uniform(0.5, 2.5) * rng.choice([-1.0, 1.0])
    where = (rng.uniform(-2.5, 2.5), rng.uniform(1.5, 3.0))
    back_pose = KNEEL if rng.random() < 0.5 else CROUCH
    keys = [Key(0.0, pose=STAND), Key(1.0, pose=ARMS_UP), Key(2.0, pose=STAND), Key(2.5, pose=STAND, hidden=True),
            Key(2.5 + gone, turn=(yaw, 0, 0, 0), at=where, pose=back_pose),
            Key(3.5 + gone, turn=(yaw, 0, 0, 0), at=where, pose=STAND),
            Key(4.5 + gone, turn=(yaw, 0, 0, 0), at=where, pose=ARMS_UP),
            Key(5.5 + gone, turn=(yaw, 0, 0, 0), at=where, pose=STAND)]
    return keys


def keys(name: str, rng: np.random.Generator) -> list[Key]:
    """The key poses of motion `name` (one of MOTIONS)."""
    makers = {"floor": _floor, "roll": _roll, "cartwheel": _cartwheel, "spin_jump": _spin_jump, "kneel": _kneel,
              "handstand": _handstand, "fight": lambda: _fight(rng), "away": lambda: _away(rng)}
    if name not in makers:
        raise ValueError(f"unknown motion '{name}' (choose from walk, {', '.join(MOTIONS)})")
    return makers[name]()


@dataclass
class Track:
    """A motion sampled at every frame: the body's turn (frames, 4), the pelvis over the floor
    (frames, 2), the lift (frames,), each joint's angles (frames, 3), and the frames the body is
    out of the volume."""

    turn: np.ndarray
    at: np.ndarray
    lift: np.ndarray
    angles: dict
    hidden: np.ndarray


def sample(key_list: list[Key], t: np.ndarray) -> Track:
    """The keys at times t (seconds after the T-pose; before 0 the first key holds). The motion
    repeats: each repeat starts where and turned as the last ended, so nothing jumps."""
    period = key_list[-1].t
    if period <= 0:
        raise ValueError("a motion's keys must span some time")
    t = np.maximum(np.asarray(t, dtype=np.float64), 0.0)
    rounds, local = np.divmod(t, period)
    times = np.array([k.t for k in key_list])
    k = np.clip(np.searchsorted(times, local, side="right") - 1, 0, len(key_list) - 2)
    u = np.clip((local - times[k]) / np.maximum(times[k + 1] - times[k], 1e-9), 0.0, 1.0)
    u = u * u * (3.0 - 2.0 * u)

    def ease(values):
        values = np.asarray(values, dtype=np.float64)
        a, b = values[k], values[k + 1]
        return a + (b - a) * (u if values.ndim == 1 else u[:, None])

    first, last = key_list[0], key_list[-1]
    turn_step = np.subtract(last.turn, first.turn)
    at_step = np.subtract(last.at, first.at)
    turn = ease([kk.turn for kk in key_list]) + rounds[:, None] * turn_step
    at = ease([kk.at for kk in key_list]) + rounds[:, None] * at_step
    angles = {j: ease([kk.pose.get(j, (0.0, 0.0, 0.0)) for kk in key_list]) for j in JOINTS}
    hidden = np.array([kk.hidden for kk in key_list])[k] & (u < 1.0)
    return Track(turn, at, ease([kk.lift for kk in key_list]), angles, hidden)
