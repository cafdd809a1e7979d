"""The back-side mesh map (MODEL.md, section 6b) measured on the project's own
tooth outlines, the ones the finite-element reference meshes (gearprofile.py).

After a torque reversal the pinion's trailing flanks carry the load. The model
does not look at the teeth to find which of them touch there: it maps the
drive-side mesh position onto the back side by a rule. Pinion tooth n, whose
drive flank stands at roll position s_n on the drive line of action, has its
back flank at s'_n = C - s_n on the back one, C being the roll constant
`spurdyn geometry --json` reports (`back_roll_constant_m`); it is a back slot
while s'_n lies in [s_A, s_E]; its partner there is wheel tooth n + 1 + n0, the
drive partner of the tooth that enters next; and the two sides are the normal
backlash apart. Here that rule is held against the outlines instead of against
its own derivation: both gears, thinned for the backlash as spurdyn says it
thins them (`thinning_m`, half of it off each flank along the normal, i.e.
each involute flank turned towards its tooth's centre by thinning / (2 rb)),
stand at the operating centre distance and turn together through a sweep of
mesh positions with their drive flanks touching; on every pinion tooth near
the mesh the closest approach of its trailing flank to the wheel's facing
flanks is found, and with it where the back contact lies, which wheel tooth
it is and how wide the gap is.

The flanks are the outline's own involute (`Gear.involute_angle`, the curve
`right_flank` samples for the FE mesh), read as a continuous curve in its roll
length so that the closest approach can be located to round-off: a coarse
search over both flanks' real extent (form to tip circle) finds the nearest
pair of points, Newton's method on the two stationarity conditions finds the
common normal. That is all it takes from the flanks: not that an involute's
normals touch its base circle, nor where the lines of action lie, nor how roll
lengths add up. The lines of action (the base circles' inner common tangents
of section 6) come in only where the model measures along them: the contact's
roll position is read off the back line as its s' is, the drive flanks are set
touching where they cross the drive line, and the meeting of the back flanks
is found where they cross the back line; that the common normals lie on the
back line is itself checked.

Frame: pinion centre at the origin, wheel centre at (0, a); polar angles from
+y towards +x, as in gearprofile.py. The pinion turns clockwise (its polar
angles grow), so the right flank of a pinion tooth, which gearprofile.py
makes the loaded one, leads; the wheel's outline is turned through 180 degrees
(its loaded right flank then faces the pinion's drive flank) and turns
anticlockwise. Tooth labels follow section 3: pinion tooth n stands n pitches
behind tooth 0 (it enters the mesh n base pitches later), wheel tooth m
likewise, and at mesh position u = 0 pinion tooth 0 enters the drive contact
at s_A with wheel tooth n0 (u0 = 0, n0 = 0: the scenario defaults).
"""

import dataclasses
import json
import subprocess

import numpy as np
import pytest
from matplotlib.path import Path
from scipy.optimize import brentq

from conftest import spurdyn
from gearprofile import Gear

# The sweep: FRACTIONS equal steps through one base pitch from u = 0, and two
# positions in each of a few mesh cycles further on (N base pitches from
# u = 0), where the labels of one gear or both have wrapped round, to check
# the tooth numbering.
FRACTIONS = 40
CYCLE_FRACTIONS = (0.137, 0.611)


def cycles(zp, zw):
    """The further mesh cycles N: the next one, the pinion's last before its
    labels wrap and one in its second turn, the wheel's last and one in its
    second turn."""
    return (1, zp - 1, zp + 3, zw - 1, zw + 2)


# Pair index in the report, and the scenario edits: both paper pairs; pair 2
# with the pinion taking 80 % of the thinning (the pinion's share alone moves
# its back flanks); and pair 1 with profile shifts at a centre distance
# 10.7 um over the zero-backlash one (13.5493 mm), where part of the backlash
# is the spread of the centres and the rest is tooth thinning.
CASES = {
    "pair 1 (18/90, m 0.25)": (0, ()),
    "pair 2 (18/360, m 0.5)": (1, ()),
    "pair 2, pinion share 0.8": (1, ("pair2.thinning_pinion_share=0.8",)),
    "pair 1 shifted, x 0.3/-0.1, a 13.56 mm": (
        0,
        (
            "gear1.profile_shift=0.3",
            "gear2.profile_shift=-0.1",
            "pair1.centre_distance_mm=13.56",
        ),
    ),
}

_REPORTS = {}


def geometry(edits):
    """`spurdyn geometry --json` of the paper baseline with `edits`, cached."""
    if edits not in _REPORTS:
        command = [spurdyn(), "geometry", "--json"]
        for edit in edits:
            command += ["--set", edit]
        out = subprocess.run(command, check=True, capture_output=True, text=True)
        _REPORTS[edits] = json.loads(out.stdout)
    return _REPORTS[edits]


def thinned(gear, thinning):
    """`gear` with `thinning` (m, along the normal) taken off its tooth, half
    off each flank: each involute turned towards the tooth's centre."""
    return dataclasses.replace(
        gear, half_tooth_angle_base=gear.half_tooth_angle_base - thinning / (2 * gear.base_radius)
    )


def rolls(gear):
    """A flank's real extent as own roll lengths: form circle to tip circle."""
    tip = np.sqrt(gear.tip_radius**2 - gear.base_radius**2)
    return max(gear.form_roll_length, 1e-3 * tip), tip


class Flank:
    """One flank of one tooth as a curve in its own roll length q: the
    outline's involute at radius hypot(rb, q), turned to the tooth's place.
    `side` +1 is the outline's right (loaded, drive) flank, -1 the left
    (back) one; `angle` is the polar angle of the tooth's centreline about
    `centre`."""

    def __init__(self, gear, centre, angle, side):
        self.gear, self.centre, self.angle, self.side = gear, centre, angle, side
        self.lo, self.hi = rolls(gear)

    def __call__(self, q):
        # Analytic in q (no hypot), so that it takes complex steps.
        q = np.asarray(q)
        radius = np.sqrt(self.gear.base_radius**2 + q * q)
        psi = self.angle + self.side * self.gear.involute_angle(radius)
        return self.centre + np.stack([radius * np.sin(psi), radius * np.cos(psi)], axis=-1)

    def tangent(self, q):
        """d/dq by a complex step: exact to round-off, also near the base
        circle where the roll length runs slowly along the flank."""
        h = 1e-20 * self.hi
        return self(q + 1j * h).imag / h

    def derivatives(self, q):
        """Point, first and second derivative (the second by central
        differences of the first: it only steers Newton)."""
        h = 1e-4 * q
        return self(q), self.tangent(q), (self.tangent(q + h) - self.tangent(q - h)) / (2 * h)

    def samples(self, count):
        q = np.linspace(self.lo, self.hi, count)
        return q, self(q)


def closest_approach(a, b, start):
    """The common normal of flanks `a` and `b` near the roll lengths `start`:
    Newton's method, damped, on d/dqa and d/dqb of |a(qa) - b(qb)|^2 / 2.
    Returns the roll lengths, the two feet and whether it is a true closest
    approach of the real flanks (both feet inside their extent, a minimum),
    or None where it runs off the flanks."""

    def f(qa, qb):
        d = a(qa) - b(qb)
        return d @ d

    def allowed(qa, qb):
        return 0.5 * a.lo < qa < 2 * a.hi and 0.5 * b.lo < qb < 2 * b.hi

    qa, qb = start
    here = f(qa, qb)
    # Steps after the first below the tolerance: they only stir the round-off.
    polish = 2
    for _ in range(100):
        pa, da, dda = a.derivatives(qa)
        pb, db, ddb = b.derivatives(qb)
        d = pa - pb
        grad = np.array([d @ da, -(d @ db)])
        hess = np.array([[da @ da + d @ dda, -(da @ db)], [-(da @ db), db @ db - d @ ddb]])
        minimum = hess[0, 0] > 0 and np.linalg.det(hess) > 0
        # Near the base circle the roll length stretches the flank very
        # unevenly, so a long step can overshoot: halve it until it descends.
        # Short Newton steps are taken whole: their descent is below the
        # round-off of the distance.
        step = np.linalg.solve(hess, -grad) if minimum else -grad / np.abs(np.diag(hess))
        short = minimum and abs(step[0]) < 1e-3 * a.hi and abs(step[1]) < 1e-3 * b.hi
        for _ in range(60):
            new = qa + step[0], qb + step[1]
            if allowed(*new) and (short or f(*new) <= here):
                break
            step = step / 2
        else:
            return None
        qa, qb = new
        here = f(qa, qb)
        if abs(step[0]) < 1e-10 * a.hi and abs(step[1]) < 1e-10 * b.hi:
            polish -= 1
            if polish < 0:
                break
    else:
        return None
    inside = a.lo <= qa <= a.hi and b.lo <= qb <= b.hi
    return qa, qb, a(qa), b(qb), bool(minimum and inside)


def _cross(u, v):
    return u[0] * v[1] - u[1] * v[0]


def crossing(flank, origin, direction, length):
    """Where `flank` crosses the segment `origin` + t `direction`, t in
    [0, length], inside its real extent: the position t, or None."""
    normal = np.array([-direction[1], direction[0]])
    q, points = flank.samples(65)
    side = (points - origin) @ normal
    f = lambda x: float((flank(x) - origin) @ normal)  # noqa: E731
    for i in np.nonzero(np.sign(side[:-1]) != np.sign(side[1:]))[0]:
        root = brentq(f, q[i], q[i + 1], xtol=1e-24, rtol=4 * np.finfo(float).eps, maxiter=200)
        t = float((flank(root) - origin) @ direction)
        if 0.0 <= t <= length:
            return t
    return None


def tooth_polygon(gear, thinning, spacing):
    """One whole tooth of the outline as polar (radius, angle) points, space
    middle to space middle: gearprofile's right flank (tip land, involute,
    fillet, root) turned towards the centreline by thinning / (2 rb), as a
    rack tooth thicker by the thinning would cut it, and its mirror image."""
    right, _ = gear.right_flank(spacing)
    right = right.copy()
    right[:, 1] -= thinning / (2 * gear.base_radius)
    half = gear.pitch_angle / 2
    right = right[(right[:, 1] > 0) & (right[:, 1] < half)]
    right = np.vstack([[gear.tip_radius, 0.0], right, [gear.root_radius, half]])
    left = right[::-1].copy()
    left[:, 1] *= -1
    return np.vstack([left, right[1:]])


def gear_polygon(tooth, gear, centre, base, offsets):
    """Closed polygon (x, y) of the teeth at polar angles `base` + j pitches
    about `centre` for the consecutive j in `offsets`, closed through the body."""
    rows = [np.column_stack([tooth[:-1, 0], tooth[:-1, 1] + j * gear.pitch_angle]) for j in offsets]
    polar = np.vstack(rows)
    inner = 0.5 * gear.root_radius
    polar = np.vstack([polar, [[inner, polar[-1, 1]], [inner, polar[0, 1]]]])
    angle = base + polar[:, 1]
    return centre + np.column_stack([polar[:, 0] * np.sin(angle), polar[:, 0] * np.cos(angle)])


def inside(points, polygon):
    """Which of `points` lie inside `polygon`."""
    return Path(polygon).contains_points(points)


class Mesh:
    """Pinion and wheel of one pair at the operating centre distance, thinned
    for the backlash, turned together with their drive flanks touching."""

    def __init__(self, report, index):
        pair = report["pairs"][index]
        # What spurdyn says: each gear's normal thinning (its full, rack-cut
        # tooth less this along the line of action), and C.
        thinning = pair["thinning_m"]
        self.thinning = thinning
        self.roll_constant = pair["back_roll_constant_m"]
        self.full = (Gear.from_report(report, index, "pinion"), Gear.from_report(report, index, "wheel"))
        self.pinion = thinned(self.full[0], thinning[0])
        self.wheel = thinned(self.full[1], thinning[1])
        self.zp, self.zw = self.pinion.teeth, self.wheel.teeth
        self.a = pair["centre_distance_m"]
        self.pb = pair["base_pitch_m"]
        self.s_a, self.s_e = pair["contact_start_m"], pair["contact_end_m"]
        self.backlash = pair["normal_backlash_m"]
        rbp, rbw = self.pinion.base_radius, self.wheel.base_radius
        self.wheel_centre = np.array([0.0, self.a])
        # The two inner common tangents of the base circles (section 6): the
        # drive line from T1 = rb_p (-sin a', cos a') along (cos a', sin a'),
        # and its mirror image about the line of centres, along which the
        # back-side roll position s' is measured from T1' = rb_p (sin a', cos a').
        cw = (rbp + rbw) / self.a
        sw = np.sqrt(1 - cw**2)
        self.t1, self.drive = rbp * np.array([-sw, cw]), np.array([cw, sw])
        self.t1_back, self.back = rbp * np.array([sw, cw]), np.array([-cw, sw])
        self.pitch_point = np.array([0.0, rbp / cw])
        self.loa = self.a * sw
        self._place()
        self._teeth = {}

    # Teeth and flanks -----------------------------------------------------

    def pinion_flank(self, n, side, turn):
        return Flank(self.pinion, np.zeros(2), turn - n * self.pinion.pitch_angle, side)

    def wheel_flank(self, m, side, turn):
        return Flank(self.wheel, self.wheel_centre, np.pi - turn + m * self.wheel.pitch_angle, side)

    def near(self, gear, centre, base, sign):
        """Labels of the teeth whose tip lies within reach of the mesh."""
        reach = 1.5 * (self.s_e - self.s_a) + 3 * np.pi * gear.module
        labels = []
        for label in range(gear.teeth):
            psi = base + sign * label * gear.pitch_angle
            tip = centre + gear.tip_radius * np.array([np.sin(psi), np.cos(psi)])
            if np.linalg.norm(tip - self.pitch_point) < reach:
                labels.append(label)
        return labels

    # Placement -------------------------------------------------------------

    def drive_position(self, turn):
        """Drive-line position of pinion tooth 0's drive flank at pinion turn `turn`."""
        return crossing(self.pinion_flank(0, +1, turn), self.t1, self.drive, self.loa)

    def _place(self):
        """The pinion's turn at u = 0, where its tooth 0's drive flank crosses
        the drive line at s_A; and the wheel's turn at which its tooth 0 touches
        pinion tooth 0 there, set in the middle of the path of contact."""
        turn = 0.0
        for _ in range(6):  # secant on the (linear) roll position of the flank
            s0 = self.drive_position(turn)
            s1 = self.drive_position(turn + 1e-4)
            turn -= (s0 - self.s_a) * 1e-4 / (s1 - s0)
        self.turn0 = turn
        u_ref = 0.5 * (self.s_e - self.s_a)
        p_turn = self.pinion_turn(u_ref)
        s_pinion = self.drive_position(p_turn)
        # First guess: the wheel's space centred on the line of centres when the
        # pinion's tooth 0 is (turn 0), carried on by the ratio.
        w_turn = self.wheel.pitch_angle / 2 + p_turn * self.pinion.base_radius / self.wheel.base_radius
        gap = lambda w: crossing(self.wheel_flank(0, +1, w), self.t1, self.drive, self.loa) - s_pinion  # noqa: E731
        for _ in range(6):
            g0, g1 = gap(w_turn), gap(w_turn + 1e-5)
            if g0 == 0.0:
                break
            w_turn -= g0 * 1e-5 / (g1 - g0)
        self.w_ref, self.u_ref = w_turn, u_ref

    def pinion_turn(self, u):
        return self.turn0 + u / self.pinion.base_radius

    def wheel_turn(self, u):
        """Rigid coupling rb_p theta_p = rb_w theta_w, drive flanks touching."""
        return self.w_ref + (u - self.u_ref) / self.wheel.base_radius

    # Measurement -----------------------------------------------------------

    def back_contacts(self, u, advance=0.0):
        """For each pinion tooth near the mesh at mesh position u, the closest
        approach of its back flank to the wheel's facing flanks, the wheel
        turned on by `advance` (m along its base circle) from the drive
        contact: {n: (m, true closest approach, s' of the pinion foot, s' of
        the wheel foot, gap along the back line, common normal's angle to the
        back line, pinion foot's distance from the back line)}."""
        p_turn, w_turn = self.pinion_turn(u), self.wheel_turn(u) + advance / self.wheel.base_radius
        pinions = self.near(self.pinion, np.zeros(2), p_turn, -1)
        wheels = self.near(self.wheel, self.wheel_centre, np.pi - w_turn, +1)
        wheel_flanks = [self.wheel_flank(m, -1, w_turn) for m in wheels]
        wheel_samples = [f.samples(120) for f in wheel_flanks]
        out = {}
        for n in pinions:
            flank = self.pinion_flank(n, -1, p_turn)
            qa, pa = flank.samples(120)
            best = None
            for m, other, (qb, pb) in zip(wheels, wheel_flanks, wheel_samples):
                dist = np.linalg.norm(pa[:, None, :] - pb[None, :, :], axis=-1)
                i, j = np.unravel_index(np.argmin(dist), dist.shape)
                if best is None or dist[i, j] < best[0]:
                    best = (dist[i, j], m, other, (qa[i], qb[j]))
            _, m, other, start = best
            found = closest_approach(flank, other, start)
            if found is None:
                out[n] = (m, False) + (np.nan,) * 5
                continue
            _, _, foot_p, foot_w, true = found
            along = lambda x: float((x - self.t1_back) @ self.back)  # noqa: E731
            chord = foot_w - foot_p
            length = np.linalg.norm(chord)
            angle = abs(_cross(chord, self.back)) / length if length > 0 else 0.0
            offset = abs(_cross(foot_p - self.t1_back, self.back))
            out[n] = (m, true, along(foot_p), along(foot_w), float(chord @ self.back), angle, offset)
        return out

    def drive_slots(self, u, advance=0.0):
        """{n: (s_n measured, the wheel tooth whose drive flank crosses the
        drive line nearest, the gap to it along the line)} for the pinion teeth
        whose drive flank crosses the drive line inside its extent."""
        p_turn, w_turn = self.pinion_turn(u), self.wheel_turn(u) + advance / self.wheel.base_radius
        wheels = {}
        for m in self.near(self.wheel, self.wheel_centre, np.pi - w_turn, +1):
            s = crossing(self.wheel_flank(m, +1, w_turn), self.t1, self.drive, self.loa)
            if s is not None:
                wheels[m] = s
        out = {}
        for n in self.near(self.pinion, np.zeros(2), p_turn, -1):
            s = crossing(self.pinion_flank(n, +1, p_turn), self.t1, self.drive, self.loa)
            if s is None:
                continue
            m = min(wheels, key=lambda m: abs(wheels[m] - s)) if wheels else None
            out[n] = (s, m, None if m is None else wheels[m] - s)
        return out

    def back_gap_by_line(self, u, n, m, advance):
        """Gap between pinion tooth n's back flank and wheel tooth m's facing
        flank, where they cross the back line, the wheel turned on by `advance`."""
        p_turn, w_turn = self.pinion_turn(u), self.wheel_turn(u) + advance / self.wheel.base_radius
        sp = crossing(self.pinion_flank(n, -1, p_turn), self.t1_back, self.back, self.loa)
        sw = crossing(self.wheel_flank(m, -1, w_turn), self.t1_back, self.back, self.loa)
        return None if sp is None or sw is None else sw - sp

    def overlap(self, u, advance=0.0, spacing_modules=1 / 40):
        """Vertices of each gear's whole outline polygon (spacing in modules)
        inside the other's, at mesh position u with the wheel turned on by
        `advance`: (pinion's inside the wheel, wheel's inside the pinion)."""
        p_turn, w_turn = self.pinion_turn(u), self.wheel_turn(u) + advance / self.wheel.base_radius
        if spacing_modules not in self._teeth:
            self._teeth[spacing_modules] = [
                tooth_polygon(gear, thin, spacing_modules * gear.module) for gear, thin in zip(self.full, self.thinning)
            ]
        polygons = []
        for gear, tooth, centre, base in zip(
            self.full, self._teeth[spacing_modules], (np.zeros(2), self.wheel_centre), (p_turn, np.pi - w_turn)
        ):
            # The teeth within a few pitches of the line of centres.
            middle = int(np.round(((np.pi if gear is self.full[1] else 0.0) - base) / gear.pitch_angle))
            reach = int(np.ceil(1.5 * (self.s_e - self.s_a) / (np.pi * gear.module))) + 3
            polygons.append(gear_polygon(tooth, gear, centre, base, range(middle - reach, middle + reach + 1)))
        pinion, wheel = polygons
        near_wheel = np.linalg.norm(pinion - self.wheel_centre, axis=1) < self.wheel.tip_radius * 1.001
        near_pinion = np.linalg.norm(wheel, axis=1) < self.pinion.tip_radius * 1.001
        return (
            int(np.count_nonzero(inside(pinion[near_wheel], wheel))),
            int(np.count_nonzero(inside(wheel[near_pinion], pinion))),
        )

    # The model's rule ---------------------------------------------------------

    def predicted(self, u):
        """Section 3 and 6b: {n: (s_n, s'_n = C - s_n, back partner, drive
        partner)} for every pinion tooth, and N (n0 = 0)."""
        big_n = int(np.floor(u / self.pb + 1e-12))
        xi = u / self.pb - big_n
        out = {}
        for n in range(self.zp):
            k = (big_n - n) % self.zp
            if k > self.zp // 2:
                k -= self.zp
            s = self.s_a + (xi + k) * self.pb
            out[n] = (s, self.roll_constant - s, (big_n - k + 1) % self.zw, (big_n - k) % self.zw)
        return out, big_n


def sweep(mesh):
    """Mesh positions u (m): FRACTIONS through one base pitch, each in the
    middle of its step (none on a slot's boundary), then a few whole cycles on."""
    positions = [(i + 0.5) / FRACTIONS * mesh.pb for i in range(FRACTIONS)]
    for big_n in cycles(mesh.zp, mesh.zw):
        positions += [(big_n + f) * mesh.pb for f in CYCLE_FRACTIONS]
    return positions


@pytest.fixture(scope="module", params=list(CASES), ids=list(CASES))
def mesh(request):
    index, edits = CASES[request.param]
    return Mesh(geometry(edits), index)


def test_the_back_slots_partners_roll_positions_and_free_play_are_the_outlines(mesh):
    """At every position of the sweep the pinion teeth whose trailing flank
    meets a wheel flank on both involutes are the model's back slots, each
    facing wheel tooth n + 1 + n0, at s' = C - s_n, with the normal backlash
    between the flanks along the back line."""
    pb = mesh.pb
    worst = dict.fromkeys(["roll", "wheel foot", "play", "meeting", "angle", "offset"], 0.0)
    counts = set()
    for u in sweep(mesh):
        predicted, big_n = mesh.predicted(u)
        where = f"u = {u / pb:.4f} pb (N = {big_n})"
        slots = {}
        for n, (m, true, sp, sw, gap, angle, offset) in mesh.back_contacts(u).items():
            if not true:
                continue
            # A slot where the flanks meet on both involutes when the play is
            # taken up at this mesh position (the pinion held, the wheel turned
            # on by the gap): then the wheel's flank must reach the pinion's
            # foot. At zero error the wheel's foot is the play further on the
            # back line, so the closest approach alone would also count the
            # teeth up to the play short of s_A.
            meeting = mesh.back_gap_by_line(u, n, m, gap)
            if meeting is None:
                continue
            slots[n] = (m, sp, sw, gap, angle, offset)
            worst["meeting"] = max(worst["meeting"], abs(meeting))
        expected = {n for n, (_, sp, *_) in predicted.items() if mesh.s_a <= sp <= mesh.s_e}
        assert set(slots) == expected, where
        counts.add(len(slots))
        for n, (m, sp, sw, gap, angle, offset) in slots.items():
            _, sp_model, partner, _ = predicted[n]
            assert m == partner, f"{where}: pinion tooth {n}'s back flank faces wheel tooth {m}, not {partner}"
            worst["roll"] = max(worst["roll"], abs(sp - sp_model) / pb)
            # Where they meet when the pinion is turned back through the play
            # instead (the wheel held): s_n falls by the play.
            worst["wheel foot"] = max(worst["wheel foot"], abs(sw - (sp_model + mesh.backlash)) / pb)
            worst["play"] = max(worst["play"], abs(gap - mesh.backlash))
            worst["angle"] = max(worst["angle"], angle)
            worst["offset"] = max(worst["offset"], offset)
    # The sweep saw the back side in single and in double contact.
    assert counts == {1, 2}, counts
    measured = ", ".join(f"{k} {v:.2g}" for k, v in worst.items())
    # Measured, in the order of CASES (pair 1 / pair 2 / pair 2 share 0.8 /
    # shifted): s' against C - s_n 2.3e-14 / 8.5e-14 / 4.8e-14 / 1.6e-14 pb
    # (the wheel's foot against C - s_n + j_n likewise, below 1e-13 pb); the
    # gap against the normal backlash 2.7e-17 / 1.4e-16 / 1.4e-16 / 1.1e-17 m;
    # the common normal's angle to the back line below 3e-12 rad and the
    # pinion's foot within 3e-17 m of it; the flanks closed by turning the
    # wheel through the gap to 2.2e-16 m. All of it is round-off of
    # coordinates of up to a = 94.5 mm. The bounds leave room for C and the
    # thinning computed another way and are still far below any slipped term:
    # the wheel's thinning taken for the pinion's moves C by 4e-3 pb in the
    # share-0.8 case, the full-thickness C by 7e-3 pb in pair 1.
    assert worst["roll"] < 1e-10, measured
    assert worst["wheel foot"] < 1e-10, measured
    assert worst["play"] < 1e-13, measured
    assert worst["meeting"] < 1e-13, measured
    # The common normals lie on the back line of section 6 (the base circles'
    # other inner tangent).
    assert worst["angle"] < 1e-10, measured
    assert worst["offset"] < 1e-14, measured


def test_the_drive_side_placement_is_section_3s_mesh_map(mesh):
    """The footing of the sweep: with the pinion turned to u = rb_p theta_p
    and the wheel coupled rigidly, the pinion teeth's drive flanks stand at
    s_A + (xi + k) pb and touch wheel teeth N - k + n0 all over [s_A, s_E], so
    that the labels and mesh positions the back side is checked at are the
    model's drive side."""
    worst_s, worst_gap = 0.0, 0.0
    for u in sweep(mesh):
        predicted, big_n = mesh.predicted(u)
        for n, (s, m, gap) in mesh.drive_slots(u).items():
            worst_s = max(worst_s, abs(s - predicted[n][0]) / mesh.pb)
            if mesh.s_a <= s <= mesh.s_e:
                drive_partner = predicted[n][3]
                assert m == drive_partner, f"u = {u / mesh.pb:.4f} pb: pinion tooth {n} drives {m}, not {drive_partner}"
                worst_gap = max(worst_gap, abs(gap))
    # Measured: 1.4e-14 / 9.8e-14 / 5.9e-14 / 2.2e-14 pb and 2e-17 / 2e-16 /
    # 1.6e-16 / 2.1e-17 m.
    assert worst_s < 1e-10, f"drive flanks' roll positions off by {worst_s:.2g} pb"
    assert worst_gap < 1e-13, f"drive flanks apart by {worst_gap:.2g} m"


def test_turning_the_wheel_through_the_play_closes_every_back_slot_at_once(mesh):
    """The gap is the free play of section 6, in delta = rb_p theta_p - rb_w
    theta_w: the wheel turned on by the normal backlash along its base circle
    closes every back slot together and opens every drive slot by as much."""
    worst_back, worst_drive = 0.0, 0.0
    for u in sweep(mesh)[::5]:
        predicted, _ = mesh.predicted(u)
        slots = [(n, back) for n, (_, sp, back, _) in predicted.items() if mesh.s_a <= sp <= mesh.s_e]
        for n, m in slots:
            worst_back = max(worst_back, abs(mesh.back_gap_by_line(u, n, m, mesh.backlash)))
        for s, _, gap in mesh.drive_slots(u, mesh.backlash).values():
            if mesh.s_a <= s <= mesh.s_e:
                worst_drive = max(worst_drive, abs(gap - mesh.backlash))
    # Measured: below 1.4e-16 m on both sides, in every case.
    assert worst_back < 1e-13, f"back flanks apart by {worst_back:.2g} m"
    assert worst_drive < 1e-13, f"drive flanks' play off by {worst_drive:.2g} m"


def test_nothing_else_of_the_outlines_touches_before_the_flanks(mesh):
    """The whole outlines, tip lands, fillets and roots too (gearprofile's
    polygons, m/40 apart, thinned likewise), do not overlap with the drive
    flanks touching nor with the wheel turned on through the normal backlash
    onto the back flanks; turned 1 % further they do. So the play is the
    outlines' own: no tip corner or fillet comes into contact first."""
    for u in sweep(mesh)[::4]:
        where = f"u = {u / mesh.pb:.4f} pb"
        for advance in (0.0, mesh.backlash):
            assert mesh.overlap(u, advance) == (0, 0), f"{where}, the wheel turned on by {advance} m"
        assert sum(mesh.overlap(u, 1.01 * mesh.backlash)) > 0, f"{where}: no overlap 1 % past the play"
