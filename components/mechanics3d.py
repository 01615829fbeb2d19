"""3-D rigid-body mechanics: World, FixedFrame, RigidBody (6 DOF, quaternion), PrescribedMotion and
force elements between two frames (PointSpringDamper, Bushing, BumpStop, and the partial
FrameForceElement for any relative-motion force law). See docs/mechanics3d.md.

Conventions (fixed here, once): every vector on a ``Frame`` is resolved in world axes; a quaternion
``q = (w, x, y, z)`` rotates frame axes into world axes; frame flows are the force and torque acting ON
the component through the frame. The equations are exact (no small-angle approximations) except where
a force law says otherwise (the Bushing's rotational part uses a small-rotation measure).
"""

from __future__ import annotations

import sympy as sp

from acausal import Component, Connection, Eq, Input, ModelError, Parameter, Variable, der

from .frames import Frame

# ----------------------------------------------------------------------------------------------
# quaternion and vector helpers (sympy, exact)
# ----------------------------------------------------------------------------------------------


def _vec(x):
    return sp.Matrix(list(x))


def cross(a, b):
    """a x b for 3-vectors (sympy Matrices or sequences)."""
    a, b = _vec(a), _vec(b)
    return sp.Matrix([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def quat_mul(p, q):
    """Hamilton product p (x) q of quaternions (w, x, y, z)."""
    p, q = _vec(p), _vec(q)
    pv, qv = p[1:, 0], q[1:, 0]
    w = p[0] * q[0] - (pv.T * qv)[0]
    v = p[0] * qv + q[0] * pv + cross(pv, qv)
    return sp.Matrix([w, v[0], v[1], v[2]])


def quat_conj(q):
    q = _vec(q)
    return sp.Matrix([q[0], -q[1], -q[2], -q[3]])


def rotation_matrix(q):
    """World-from-frame rotation matrix of a quaternion (w, x, y, z).

    The homogeneous form divided by |q|^2 is an exact rotation for any non-zero q, so a slow numerical
    drift of the quaternion's norm never distorts the body (the norm itself is conserved by the
    kinematic equation and has no effect on the physics)."""
    Rh, n = _rotation_h(q)
    return Rh / n


def _rotation_h(q):
    w, x, y, z = _vec(q)
    n = w**2 + x**2 + y**2 + z**2
    return sp.Matrix([
        [w**2 + x**2 - y**2 - z**2, 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), w**2 - x**2 + y**2 - z**2, 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), w**2 - x**2 - y**2 + z**2]]), n


def rotate(q, vec):
    """R(q) vec, with the division by |q|^2 applied once (smaller inlined expressions)."""
    Rh, n = _rotation_h(q)
    return (Rh * _vec(vec)) * (1 / n)


def rotate_back(q, vec):
    """R(q)^T vec: a world vector resolved in the frame's axes."""
    Rh, n = _rotation_h(q)
    return (Rh.T * _vec(vec)) * (1 / n)


def quat_from_cardan(roll, pitch, yaw):
    """Quaternion of R = Rz(yaw) Ry(pitch) Rx(roll) (sympy expressions, radians)."""
    qx = sp.Matrix([sp.cos(roll / 2), sp.sin(roll / 2), 0, 0])
    qy = sp.Matrix([sp.cos(pitch / 2), 0, sp.sin(pitch / 2), 0])
    qz = sp.Matrix([sp.cos(yaw / 2), 0, 0, sp.sin(yaw / 2)])
    return quat_mul(qz, quat_mul(qy, qx))


def small_rotation(qa, qb):
    """Rotation vector of frame b relative to frame a, in a's axes, as sin(angle) * axis.

    vee((R_rel - R_rel^T) / 2) for R_rel = R_a^T R_b, computed from the relative quaternion
    (2 w v / |q|^2): exact to first order, insensitive to the quaternions' signs."""
    qr = quat_mul(quat_conj(qa), qb)
    n = qr[0]**2 + qr[1]**2 + qr[2]**2 + qr[3]**2
    return 2 * qr[0] * qr[1:, 0] / n


# ----------------------------------------------------------------------------------------------
# relative motion of two frames and the reactions of an element between them (shared by the force
# elements here and by elements of other libraries mounted between frames, e.g. the 3-D air spring)
# ----------------------------------------------------------------------------------------------

def relative_motion(a, b):
    """Kinematics of frame b's origin seen from frame a.

    Returns ``(Ra, delta, d, v_rel)``: R(a.q), delta = b.r - a.r (world), d = Ra^T delta (a's axes) and
    its exact time derivative v_rel = Ra^T (b.v - a.v - a.w x delta) (a's axes)."""
    Ra = rotation_matrix(a.q)
    delta = b.r - a.r
    return Ra, delta, Ra.T * delta, Ra.T * (b.v - a.v - cross(a.w, delta))


def reaction_equations(a, b, Ra, delta, force_on_b, torque_on_b=None):
    """Flow equations of an element applying ``force_on_b`` (and ``torque_on_b``; both 3-vectors in a's
    axes) to frame b at b's origin, and the opposite force on frame a with the moment of the offset
    (torque -delta x F), so the element itself is in force and moment balance."""
    F = Ra * _vec(force_on_b)
    T = sp.zeros(3, 1) if torque_on_b is None else Ra * _vec(torque_on_b)
    return [Eq(b.f, -F), Eq(b.t, -T), Eq(a.f, F), Eq(a.t, T + cross(delta, F))]


# ----------------------------------------------------------------------------------------------
# the direct-connection check
# ----------------------------------------------------------------------------------------------

def _walk(node):
    yield node
    for child in node._children.values():
        yield from _walk(child)


def _frames_below(node):
    return sum(1 for n in _walk(node) if isinstance(n, Frame))


def _connections_of(comp):
    out = list(getattr(comp, "_runtime_connections", []))
    if getattr(comp, "_no_inner_frame_connections", False) or _frames_below(comp) < 2:
        return out   # our own components never connect ports inside themselves; a connection of
        #              frames needs two of them in the subtree

    def flat(items):
        for it in items:
            if isinstance(it, (list, tuple)):
                yield from flat(it)
            elif isinstance(it, Connection):
                yield it
    try:
        out += list(flat(comp.equations() or []))
    except Exception:  # noqa: BLE001 - flatten reports a broken equations() itself
        pass
    return out


def check_frame_connections(model):
    """Refuse connection sets of Frames with two components defining the frame's motion (two bodies,
    a body and a FixedFrame, ...) or with force-element frames and nothing defining the motion.

    Called by every mechanics3d component's ``equations()``; the result is memoised on the root for an
    unchanged tree, so the check costs one walk of the tree per compile."""
    root = model.root()
    nodes = list(_walk(root))
    fingerprint = tuple((id(n), len(getattr(n, "_runtime_connections", ()))) for n in nodes)
    if root.__dict__.get("_mech3d_checked") == fingerprint or root.__dict__.get("_mech3d_checking"):
        return     # unchanged since the last check, or called from an equations() this check evaluates
    root.__dict__["_mech3d_checking"] = True
    try:
        _check_groups(nodes)
    finally:
        root.__dict__["_mech3d_checking"] = False
    root.__dict__["_mech3d_checked"] = fingerprint


def _check_groups(nodes):
    parent = {}

    def find(a):
        parent.setdefault(a, a)
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    frames = {}
    for n in nodes:
        if isinstance(n, Frame):
            frames[id(n)] = n
            find(id(n))
    for n in nodes:
        if not isinstance(n, Component):
            continue
        for conn in _connections_of(n):
            ids = [id(e) for e in conn.elements if isinstance(e, Frame)]
            for other in ids[1:]:
                ra, rb = find(ids[0]), find(other)
                if ra != rb:
                    parent[rb] = ra
    groups = {}
    for i in frames:
        groups.setdefault(find(i), []).append(frames[i])
    undriven = []
    for members in groups.values():
        drivers = [f for f in members if f._name in getattr(f._parent, "_driving_frames", lambda: ())()]
        passive = [f for f in members if getattr(f._parent, "_frame_element", False) and f not in drivers]
        if len(drivers) > 1:
            a, b = drivers[0], drivers[1]
            raise ModelError(
                f"frames '{a.path}' ({type(a._parent).__name__}) and '{b.path}' ({type(b._parent).__name__}) "
                f"are connected directly, but both define the frame's motion (position, orientation and "
                f"velocities): a rigid frame-to-frame connection between two bodies would be an "
                f"over-determined, index-3 constraint that acausal.components.mechanics3d does not build. "
                f"Put a Bushing (stiff, for a near-rigid joint) or another force element (PointSpringDamper, "
                f"BumpStop, a FrameForceElement) between them, or merge the two bodies into one RigidBody "
                f"with markers.")
        if passive and not drivers:
            undriven.append(" + ".join(f"'{f.path}'" for f in passive))
    if undriven:
        more = f" (and {len(undriven) - 6} more)" if len(undriven) > 6 else ""
        raise ModelError(
            f"force-element frame(s) {', '.join(undriven[:6])}{more} are not connected to anything that defines "
            f"a frame's motion ('+' joins frames connected to each other); connect each to a RigidBody frame or "
            f"marker, a FixedFrame, the World or a PrescribedMotion")


class _Mech3D(Component):
    """Common base of the 3-D mechanics components (leaf components: they connect nothing inside)."""

    _no_inner_frame_connections = True   # the frame check need not evaluate its equations()
    _frame_element = True     # its frames read motion from what they are connected to (unless driving)

    def _driving_frames(self):
        """Names of the Frame connectors whose potentials this component defines."""
        return ()

    def equations(self):
        check_frame_connections(self)
        return self.frame_equations()

    def frame_equations(self):
        return []


def _frame_at_rest(frame, r, q):
    return [Eq(frame.r, _vec(r)), Eq(frame.q, _vec(q)), Eq(frame.v, sp.zeros(3, 1)),
            Eq(frame.w, sp.zeros(3, 1))]


# ----------------------------------------------------------------------------------------------
# sources of motion
# ----------------------------------------------------------------------------------------------

class World(_Mech3D):
    """The inertial frame at the origin. ``g`` documents the model's gravity; every RigidBody carries its
    own ``g`` parameter (default the same (0, 0, -9.81))."""

    g = Parameter([0.0, 0.0, -9.81], unit="m/s2", shape=3, doc="gravity acceleration in world axes")
    frame = Frame()

    def _driving_frames(self):
        return ("frame",)

    def frame_equations(self):
        return _frame_at_rest(self.frame, [0, 0, 0], [1, 0, 0, 0])


class FixedFrame(_Mech3D):
    """A frame fixed in the world at position r0 with orientation q0 (unit quaternion w, x, y, z)."""

    r0 = Parameter([0.0, 0.0, 0.0], unit="m", shape=3, doc="position of the frame in world axes")
    q0 = Parameter([1.0, 0.0, 0.0, 0.0], unit="1", shape=4, doc="orientation (unit quaternion w, x, y, z)")
    frame = Frame()

    def _driving_frames(self):
        return ("frame",)

    def frame_equations(self):
        return _frame_at_rest(self.frame, self.r0, self.q0)


def _as_source(value):
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return sp.Float(value)
    return value


class PrescribedMotion(_Mech3D):
    """A frame moved along a given path (a shaker, an actuator, a bogie frame on a test rig).

    ``position``: three sources (x, y, z in world axes, m); ``angles``: three sources (roll, pitch,
    yaw in rad; orientation R = Rz(yaw) Ry(pitch) Rx(roll)). Each source is a number, a sympy
    expression of ``acausal.time``, an (n, 2) table of (time, value) or a callable f(t). The frame's
    velocity and angular velocity are the exact derivatives (tables: of their cubic spline).

    A subclass may instead override ``motion()`` to return the position and angles as expressions of
    time and its own parameters (a rig whose amplitudes change without recompiling).
    ``markers={"left": (x, y, z), ...}`` adds Frame connectors moving rigidly with the frame at those
    offsets (frame axes), and ``shape=`` declares a visual, both as for ``RigidBody``."""

    u_r = Input(0.0, unit="m", shape=3, doc="prescribed position of the frame, world axes")
    u_a = Input(0.0, unit="rad", shape=3, doc="prescribed Cardan angles roll, pitch, yaw (R = Rz Ry Rx)")
    frame = Frame()
    _marker_names: tuple = ()

    def __new__(cls, name=None, position=(0.0, 0.0, 0.0), angles=(0.0, 0.0, 0.0), markers=None, shape=None,
                **modifiers):
        if markers:
            cls = _marker_class(cls, tuple(markers))
        return super().__new__(cls)

    def __init__(self, name=None, position=(0.0, 0.0, 0.0), angles=(0.0, 0.0, 0.0), markers=None, shape=None,
                 **modifiers):
        if len(position) != 3 or len(angles) != 3:
            raise ModelError("PrescribedMotion: position and angles take three sources each")
        super().__init__(name, **_marker_modifiers(type(self), markers), **modifiers)
        self.set_input("u_r", tuple(_as_source(p) for p in position))
        self.set_input("u_a", tuple(_as_source(a) for a in angles))
        self.shape = _check_shape(shape)

    def _driving_frames(self):
        return ("frame",) + tuple(self._marker_names)

    def motion(self):
        """(position, angles): 3 + 3 expressions of time (default: the inputs u_r and u_a)."""
        return self.u_r, self.u_a

    def frame_equations(self):
        position, angles = self.motion()
        position, angles = _vec(position), list(angles)
        # the angular velocity from dq/dt, differentiating with respect to placeholder angles (a source
        # may be a plain number)
        s = (sp.Dummy("roll", real=True), sp.Dummy("pitch", real=True), sp.Dummy("yaw", real=True))
        qs = quat_from_cardan(*s)
        dq = sum((qs.diff(s[j]) * der(angles[j]) for j in range(3)), sp.zeros(4, 1))
        subs = dict(zip(s, angles))
        q, dq = qs.xreplace(subs), dq.xreplace(subs)
        w = 2 * quat_mul(dq, quat_conj(q))[1:, 0]     # world angular velocity of a unit quaternion
        R = _rotation_h(q)[0]                         # q is a unit quaternion by construction
        v = der(position)
        eqs = [Eq(self.frame.r, position), Eq(self.frame.v, v), Eq(self.frame.q, q),
               Eq(self.frame.w, w)]
        for n in self._marker_names:
            mk, rc = getattr(self, n), R * getattr(self, f"{n}_offset")
            eqs += [Eq(mk.r, position + rc), Eq(mk.v, v + cross(w, rc)), Eq(mk.q, q), Eq(mk.w, w)]
        return eqs

    def visuals(self):
        return _shape_visuals(self, f"{self.path}.frame")


# ----------------------------------------------------------------------------------------------
# the rigid body
# ----------------------------------------------------------------------------------------------

_MARKER_CLASSES: dict = {}


def _marker_class(cls, names):
    """The subclass of ``cls`` with Frame connectors ``names`` and their offset parameters (cached)."""
    key = (cls, names)
    sub = _MARKER_CLASSES.get(key)
    if sub is None:
        for n in names:     # checked against the class the markers are added to
            if not (isinstance(n, str) and n.isidentifier()) or n.startswith("_") or hasattr(cls, n) \
                    or n in cls._declarations or hasattr(cls, f"{n}_offset"):
                raise ModelError(f"{cls.__name__} marker name {n!r} is not a free identifier (it names a "
                                 f"declaration, part, method or attribute of {cls.__name__}, or starts with '_'); "
                                 f"choose another name")
        ns = {"__module__": cls.__module__, "__doc__": cls.__doc__, "_marker_names": names}
        for n in names:
            ns[n] = Frame()
            ns[f"{n}_offset"] = Parameter([0.0, 0.0, 0.0], unit="m", shape=3,
                                          doc=f"position of marker '{n}' in body axes (from the centre of mass)")
        sub = type(cls.__name__, (cls,), ns)
        _MARKER_CLASSES[key] = sub
    return sub


class RigidBody(_Mech3D):
    """A free rigid body (6 DOF) with its frame at the centre of mass and optional marker frames.

    States: position ``r`` and velocity ``v`` of the centre of mass (world), quaternion ``q`` (w, x, y,
    z; world from body) and angular velocity ``w`` in BODY axes. Equations: Newton in world axes,
    dq/dt = q (x) (0, w) / 2, Euler's equations I dw/dt + w x (I w) = torque (body axes) with the full
    inertia tensor about the centre of mass.

    ``markers={"top_left": (x, y, z), ...}`` adds Frame connectors ``body.top_left`` at those offsets
    (body axes; parameters ``body.top_left_offset[0..2]``). ``shape=("box", (lx, ly, lz), (r, g, b))``,
    ``("cylinder", (radius, height), color)`` or ``("sphere", (radius,), color)`` declares the visual;
    an optional fourth item places it at an offset (body axes)."""

    m = Parameter(1.0, unit="kg", doc="mass")
    I = Parameter([1.0, 1.0, 1.0], unit="kg.m2", shape=3, doc="moments of inertia Ixx, Iyy, Izz (body axes, CoM)")
    I_prod = Parameter([0.0, 0.0, 0.0], unit="kg.m2", shape=3,
                       doc="products of inertia Ixy, Ixz, Iyz (tensor entries, body axes, CoM); free "
                           "parameters only with full_inertia=True, else bound to zero")
    g = Parameter([0.0, 0.0, -9.81], unit="m/s2", shape=3, doc="gravity acceleration in world axes")
    r = Variable(0.0, unit="m", shape=3, doc="position of the centre of mass, world axes")
    v = Variable(0.0, unit="m/s", shape=3, doc="velocity of the centre of mass, world axes")
    q = Variable([1.0, 0.0, 0.0, 0.0], unit="1", shape=4, doc="orientation quaternion (w, x, y, z), world from body")
    w = Variable(0.0, unit="rad/s", shape=3, doc="angular velocity in body axes")
    frame = Frame()
    _marker_names: tuple = ()

    def __new__(cls, name=None, markers=None, shape=None, full_inertia=None, **modifiers):
        if markers:
            cls = _marker_class(cls, tuple(markers))
        return super().__new__(cls)

    def __init__(self, name=None, markers=None, shape=None, full_inertia=None, **modifiers):
        super().__init__(name, **_marker_modifiers(type(self), markers), **modifiers)
        self.shape = _check_shape(shape)
        if full_inertia is None:
            full_inertia = "I_prod" in modifiers and any(float(v) != 0 for v in modifiers["I_prod"])
        self.full_inertia = bool(full_inertia)

    def _driving_frames(self):
        return ("frame",) + tuple(self._marker_names)

    def inertia(self):
        (ixx, iyy, izz), (ixy, ixz, iyz) = self.I, self.I_prod
        return sp.Matrix([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])

    def _inverse_inertia(self):
        """Symbolic inverse of the inertia tensor (adjugate / determinant): Euler's equations are then
        explicit in dw/dt, with no linear solve left for run time."""
        J = self.inertia()
        return J.adjugate() / J.det()

    def bindings(self):
        if self.full_inertia:
            return {}
        return {p: 0 for p in self.I_prod}

    def frame_equations(self):
        # Written to keep the inlined expressions small (the compiler substitutes every explicit
        # solution into the right-hand side): marker velocities as v + R (w x c), torques resolved in
        # body axes as c x (R^T f) rather than R^T ((R c) x f), the 1/|q|^2 of R applied once.
        q = self.q
        force = self.frame.f + self.m * self.g
        tau = rotate_back(q, self.frame.t)
        eqs = []
        w_world = rotate(q, self.w)
        for n in self._marker_names:
            mk = getattr(self, n)
            c = getattr(self, f"{n}_offset")
            force += mk.f
            tau += rotate_back(q, mk.t) + cross(c, rotate_back(q, mk.f))
            eqs += [Eq(mk.r, self.r + rotate(q, c)), Eq(mk.q, q),
                    Eq(mk.v, self.v + rotate(q, cross(self.w, c))), Eq(mk.w, w_world)]
        J = self.inertia()
        eqs += [Eq(der(self.r), self.v),
                Eq(der(self.v), force / self.m),
                Eq(der(q), quat_mul(q, [0, self.w[0], self.w[1], self.w[2]]) / 2),
                Eq(der(self.w), self._inverse_inertia() * (tau - cross(self.w, J * self.w))),
                Eq(self.frame.r, self.r), Eq(self.frame.q, q), Eq(self.frame.v, self.v),
                Eq(self.frame.w, w_world)]
        return eqs

    def visuals(self):
        return _shape_visuals(self, self.path)


def _marker_modifiers(cls, markers):
    """Validate ``markers={name: offset}`` of a body-like component; the offset modifiers."""
    markers = dict(markers or {})
    for n, off in markers.items():      # the names were checked when the marker class was made
        if len(tuple(off)) != 3:
            raise ModelError(f"{cls.__name__} marker '{n}': offset needs three coordinates, got {off!r}")
    return {f"{n}_offset": list(off) for n, off in markers.items()}


def _shape_visuals(comp, frame):
    if comp.shape is None:
        return []
    from acausal.viz import Visual
    kind, size, color, offset = comp.shape
    return [Visual(kind=kind, frame=frame, size=tuple(float(s) for s in size), offset=offset,
                   color=tuple(float(c) for c in color), name=comp.path)]


def _check_shape(shape):
    """``(kind, size[, color[, offset]])`` -> a 4-tuple, or a ModelError that says what to give."""
    if shape is None:
        return None
    shape = tuple(shape)
    defaults = ((0.6, 0.6, 0.6), (0.0, 0.0, 0.0))
    if 2 <= len(shape) <= 4:
        shape = shape + defaults[len(shape) - 2:]
    if (len(shape) != 4 or shape[0] not in ("box", "cylinder", "sphere") or len(tuple(shape[2])) != 3
            or len(tuple(shape[3])) != 3):
        raise ModelError(f"shape: give (kind, size, color[, offset]) with kind box, cylinder or sphere, color "
                         f"(r, g, b) and offset (x, y, z) in the frame's axes, got {shape!r}")
    kind, size, color, offset = shape
    return kind, tuple(size), tuple(color), tuple(float(o) for o in offset)


# ----------------------------------------------------------------------------------------------
# force elements
# ----------------------------------------------------------------------------------------------

class _TwoFrames(_Mech3D):
    a = Frame()
    b = Frame()


class PointSpringDamper(_TwoFrames):
    """Linear spring and damper in parallel between the origins of frames a and b, along the line joining
    them: tension f = c (L - L0) + d dL/dt pulls the points together. Needs L > 0. Drawn as a rod of
    ``radius`` between the two points."""

    c = Parameter(1.0, unit="N/m", doc="stiffness")
    d = Parameter(0.0, unit="N.s/m", doc="damping coefficient")
    L0 = Parameter(0.0, unit="m", doc="unstretched length")
    L = Variable(1.0, unit="m", doc="distance between the frame origins")
    f = Variable(0.0, unit="N", doc="tension (positive pulls the frames together)")

    def __init__(self, name=None, radius=0.02, color=(0.75, 0.55, 0.15), **modifiers):
        super().__init__(name, **modifiers)
        self.draw_radius, self.draw_color = float(radius), tuple(color)

    def visuals(self):
        from acausal.viz import Visual
        return [Visual(kind="cylinder", frame=f"{self.path}.a", to_frame=f"{self.path}.b", size=(self.draw_radius,),
                       color=self.draw_color, name=self.path)]

    def frame_equations(self):
        delta = self.b.r - self.a.r
        e = delta / self.L
        L_dot = (delta.T * (self.b.v - self.a.v))[0] / self.L
        fv = self.f * e                                   # force the element applies to a (towards b)
        return [Eq(self.L, sp.sqrt((delta.T * delta)[0])),
                Eq(self.f, self.c * (self.L - self.L0) + self.d * L_dot),
                Eq(self.a.f, -fv), Eq(self.b.f, fv),
                Eq(self.a.t, sp.zeros(3, 1)), Eq(self.b.t, sp.zeros(3, 1))]


class FrameForceElement(_TwoFrames):
    """Partial mount for relative-motion force laws between frames a and b.

    Gives ``d`` = position of b's origin relative to a's origin, in a's axes, and ``v_rel`` = its time
    derivative (the velocity of b's origin seen from frame a, in a's axes: R_a^T (v_b - v_a - w_a x
    (r_b - r_a))). A subclass defines ``force_law(d, v_rel)``: the force (3, in a's axes) that the element
    applies to frame b; the equal and opposite force acts on frame a, with the moment of the offset
    (r_b - r_a) x F, so the element is in balance. The force is also kept as the variable ``f`` (a's
    axes)."""

    d = Variable(0.0, unit="m", shape=3, doc="position of b relative to a, in a's axes")
    v_rel = Variable(0.0, unit="m/s", shape=3, doc="time derivative of d (velocity of b seen from a, a's axes)")
    f = Variable(0.0, unit="N", shape=3, doc="force applied to frame b, in a's axes (the opposite acts on a)")

    def force_law(self, d, v_rel):
        raise NotImplementedError(f"{type(self).__name__} must define force_law(d, v_rel)")

    def torque_law(self):
        """Extra torque applied to frame b, in a's axes (the opposite acts on a). Default none."""
        return None

    def frame_equations(self):
        Ra, delta, d, v_rel = relative_motion(self.a, self.b)
        law = _vec(self.force_law(self.d, self.v_rel))
        if law.shape != (3, 1):
            raise ModelError(f"{self.describe()}.force_law must return 3 components, got shape {law.shape}")
        return ([Eq(self.d, d), Eq(self.v_rel, v_rel), Eq(self.f, law)]
                + reaction_equations(self.a, self.b, Ra, delta, self.f, self.torque_law()))


class FrameForceTorqueElement(FrameForceElement):
    """FrameForceElement with a rotational part: ``phi`` = small rotation of b relative to a (a's axes;
    sin(angle) * axis, exact to first order) and ``w_rel`` = angular velocity of b relative to a (a's
    axes). A subclass defines ``force_law(d, v_rel)`` and ``moment_law(phi, w_rel)`` (the torque on b,
    a's axes)."""

    phi = Variable(0.0, unit="rad", shape=3, doc="small rotation of b relative to a, a's axes")
    w_rel = Variable(0.0, unit="rad/s", shape=3, doc="angular velocity of b relative to a, a's axes")
    tau = Variable(0.0, unit="N.m", shape=3, doc="torque applied to frame b, in a's axes")

    def moment_law(self, phi, w_rel):
        return sp.zeros(3, 1)

    def torque_law(self):
        return self.tau

    def frame_equations(self):
        Ra = rotation_matrix(self.a.q)
        return super().frame_equations() + [
            Eq(self.phi, small_rotation(self.a.q, self.b.q)),
            Eq(self.w_rel, Ra.T * (self.b.w - self.a.w)),
            Eq(self.tau, _vec(self.moment_law(self.phi, self.w_rel)))]


class Bushing(FrameForceTorqueElement):
    """Linear 6-direction stiffness and damping between frames a and b, in a's axes (a rubber bushing, a
    primary suspension). Unloaded, b sits at ``d0`` (a's axes) with the same orientation as a.
    Force on b: -c (d - d0) - d_t v_rel; torque on b: -c_rot phi - d_rot w_rel (diagonal, a's axes)."""

    c = Parameter([1e6, 1e6, 1e6], unit="N/m", shape=3, doc="translational stiffness along a's x, y, z")
    d_t = Parameter([0.0, 0.0, 0.0], unit="N.s/m", shape=3, doc="translational damping along a's x, y, z")
    c_rot = Parameter([1e4, 1e4, 1e4], unit="N.m/rad", shape=3, doc="rotational stiffness about a's x, y, z")
    d_rot = Parameter([0.0, 0.0, 0.0], unit="N.m.s/rad", shape=3, doc="rotational damping about a's x, y, z")
    d0 = Parameter([0.0, 0.0, 0.0], unit="m", shape=3, doc="unloaded position of b relative to a, a's axes")

    def force_law(self, d, v_rel):
        return sp.Matrix([-self.c[i] * (d[i] - self.d0[i]) - self.d_t[i] * v_rel[i] for i in range(3)])

    def moment_law(self, phi, w_rel):
        return sp.Matrix([-self.c_rot[i] * phi[i] - self.d_rot[i] * w_rel[i] for i in range(3)])


class BumpStop(FrameForceElement):
    """Unilateral contact along the axis ``n`` (unit vector in a's axes): with s = n . (d - d0), contact
    begins when b has approached a by ``gap`` (s < -gap); then the force on b is (c pen - dc ds/dt) n with
    pen = -gap - s, zero otherwise. Contact opening and closing are events."""

    c = Parameter(1e6, unit="N/m", doc="contact stiffness")
    dc = Parameter(0.0, unit="N.s/m", doc="contact damping (only while in contact)")
    gap = Parameter(0.0, unit="m", doc="free travel in compression before contact")
    n = Parameter([0.0, 0.0, 1.0], unit="1", shape=3, doc="axis of the stop (unit vector, a's axes)")
    d0 = Parameter([0.0, 0.0, 0.0], unit="m", shape=3, doc="nominal position of b relative to a, a's axes")
    pen = Variable(0.0, unit="m", doc="penetration (positive in contact)")

    def force_law(self, d, v_rel):
        s = (self.n.T * (d - self.d0))[0]
        s_dot = (self.n.T * v_rel)[0]
        self._pen_expr = -self.gap - s
        mag = sp.Piecewise((self.c * self.pen - self.dc * s_dot, self.pen > 0), (0, True))
        return mag * self.n

    def frame_equations(self):
        eqs = super().frame_equations()
        return eqs + [Eq(self.pen, self._pen_expr)]


__all__ = ["World", "FixedFrame", "PrescribedMotion", "RigidBody", "PointSpringDamper", "FrameForceElement",
           "FrameForceTorqueElement", "Bushing", "BumpStop", "check_frame_connections", "quat_mul",
           "quat_conj", "rotation_matrix", "quat_from_cardan", "small_rotation", "cross", "relative_motion",
           "reaction_equations", "Frame"]
