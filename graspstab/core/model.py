"""The grasp description: two objects touching at one point, held by fingers.

Section 2 of the paper.  A :class:`Grasp` is two :class:`GraspedObject`
records (object 1 first), each made of the :class:`Contact` it makes with the
other object and the :class:`Finger` records that hold it.  Every position and
normal is written in that object's own frame Sigma_oi; only the contact
between the objects ties the two frames together, so each object may be
described in whatever frame is convenient for it.

Every number may be a numpy array (a *batch*): all of them broadcast
together, vectors carrying their two components on the last axis, and the
analysis then returns one result per element of the batch.  A sweep over
kappa_co, phi, f_x, a stiffness ... is therefore one call, not a Python loop.

The records check themselves when a :class:`Grasp` is made: a grasp that is
made at all is one the model of the paper can analyse.  Problems raise
:class:`~graspstab.errors.GraspError` naming the field, e.g.
``objects[1].fingers[0].stiffness``.

The frames (Sigma_oi, Sigma_coi, ...) and the symbols (kappa_co, ...) are
those of :doc:`/book/notation`; every number is in SI units.

For example:

>>> spring = dict(finger_curvature=200.0, stiffness=[500.0, 500.0],
...               force=[3.0, 0.0], friction=True)
>>> g = Grasp(
...     objects=(
...         GraspedObject(
...             Contact(position=[0.02, 0.0], normal=[1.0, 0.0],
...                     curvature=30.0),
...             (Finger(position=[-0.02, 0.0], normal=[-1.0, 0.0],
...                     curvature=50.0, name="11", **spring),)),
...         GraspedObject(
...             Contact(position=[-0.02, 0.0], normal=[-1.0, 0.0],
...                     curvature=30.0),
...             (Finger(position=[0.02, 0.0], normal=[1.0, 0.0],
...                     curvature=50.0, name="21", **spring),)),
...     ),
...     object_friction=False,
... )
>>> g.batch_shape, g.n_coordinates
((), 5)
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field, fields, replace
from typing import NamedTuple

import numpy as np

from ..errors import GraspError, describe, one_line

#: Tolerance on the length of a unit normal, |n| = 1 to this.
UNIT_NORMAL_TOL = 1e-9
#: A frictionless finger's tangential force counts as zero below this fraction of the force.
TANGENTIAL_FORCE_TOL = 1e-12

# -- the ranges a grasp must lie in (SI units) ---------------------------------------------------------
# A real grasp never leaves them; far outside them a number is no size of a grasp, and the products the
# Hessian is made of (stiffness x length^2, force x length, curvature x length) lose their meaning long
# before they overflow float64 (a finger at 1e200 m gives inf and nan).  Checked for grasp files and for
# grasps made in Python alike; the JSON schema states them too (tests/test_grasp_file.py compares).
#: Largest coordinate of a contact point or a centre of mass, m: a grasp up to 1 km across.
MAX_LENGTH = 1e3
#: Largest abs(curvature), 1/m: a radius of curvature of at least 1 nm.
MAX_CURVATURE = 1e9
#: Smallest abs(curvature) at the contact between the objects, 1/m: a radius of at most 1000 km
#: (eq 6 turns each object about its centre of curvature there, 1/kappa_coi away).
MIN_CONTACT_CURVATURE = 1e-6
#: Smallest curvature + finger_curvature at a finger contact, 1/m: flatter together is a line contact.
MIN_CURVATURE_SUM = 1e-6
#: The stiffness of a spring, N/m: from a hair spring to far stiffer than any real contact.
STIFFNESS_RANGE = (1e-6, 1e18)
#: Largest abs() of a component of a fingertip force, N (a million times what a hand presses).
MAX_FORCE = 1e9
#: The mass of an object, kg, and its moment of inertia, kg m^2.
MASS_RANGE = (1e-12, 1e9)
MOMENT_RANGE = (1e-30, 1e15)
#: The most fingers one object may have (a hand has at most a few dozen contacts).
MAX_FINGERS = 100
#: The longest name of a finger, characters.
MAX_NAME = 100


_PLAIN = (float, int)  # Python numbers as a file or a call gives them (bool, a subclass of int, is not one)


def as_float_array(value, name: str) -> np.ndarray:
    """A read-only float array of real numbers (no text, bool, complex or None).

    Parameters
    ----------
    value : array_like
        A real number or a (nested) sequence or array of them, in its
        field's unit.
    name : str
        The field the error names (``objects[0].contact.curvature``).

    Returns
    -------
    numpy.ndarray
        A float64 copy, same shape, not writeable.

    Raises
    ------
    GraspError
        Naming ``name``, when value is not real numbers (or beyond the
        float range).
    """
    return _as_float_array(value, name)


def _as_float_array(value, name: str) -> np.ndarray:
    """:func:`as_float_array` without the argument check of the public name (the records call it)."""
    kind = type(value)
    if kind is np.ndarray and value.dtype.kind == "f" or kind is float or kind is list and len(value) == 2 and \
            type(value[0]) in _PLAIN and type(value[1]) in _PLAIN and not (
                type(value[0]) is int and abs(value[0]) > 2 ** 53 or type(value[1]) is int and abs(value[1]) > 2 ** 53):
        arr = np.array(value, dtype=float)  # the common cases (a float array, a number, a file's vector): no check
        arr.flags.writeable = False
        return arr

    def problem():  # described only when there is one (describing an array costs more than checking it)
        return f"must be a number or an array of numbers (got {describe(value)})"

    try:
        raw = np.asarray(value)
    except Exception:  # noqa: BLE001 - ragged nesting, or an object numpy cannot take
        raise GraspError(name, problem()) from None
    if raw.dtype.kind == "O" and not all(isinstance(x, numbers.Real) and not isinstance(x, bool | np.bool_)
                                         for x in raw.flat):
        raise GraspError(name, problem())
    if raw.dtype.kind not in "iufO":  # bool, text, complex, dates ...
        raise GraspError(name, problem())
    try:
        arr = np.array(raw, dtype=float)
    except OverflowError:  # a Python int beyond the float range
        raise GraspError(name, f"must be a number within the float range, |x| < 1.8e308 (got "
                         f"{describe(next(x for x in raw.flat if abs(x) > 1.7e308))})") from None
    arr.flags.writeable = False
    return arr


def _as_bool(value, name: str) -> bool:
    if not isinstance(value, bool | np.bool_):
        raise GraspError(name, f"must be True or False (got {describe(value)})")
    return bool(value)


@dataclass(frozen=True, eq=False)
class Contact:
    """The contact of object i with the other object (eqs 1-2, 7)."""

    position: np.ndarray  # oi c_coi: contact point in Sigma_oi, (..., 2), m
    normal: np.ndarray  # oi n_coi: outward unit normal of object i there, (..., 2)
    curvature: np.ndarray  # kappa_coi: curvature of object i there, (...), 1/m (< 0: concave)

    def __post_init__(self):
        for name in _numbers(self):
            object.__setattr__(self, name, _as_float_array(getattr(self, name), name))


@dataclass(frozen=True, eq=False)
class Finger:
    """Finger j holding object i: its contact and its 2-D spring (eqs 1-2, 5)."""

    position: np.ndarray  # oi c_cij: contact point in Sigma_oi, (..., 2), m
    normal: np.ndarray  # oi n_cij: outward unit normal of the object there, (..., 2)
    curvature: np.ndarray  # kappa_cij: curvature of the object there, (...), 1/m
    finger_curvature: np.ndarray  # kappa_fij: curvature of the fingertip, (...), 1/m
    stiffness: np.ndarray  # [k_xij, k_yij]: spring stiffness along Sigma_fij, (..., 2), N/m
    force: np.ndarray  # f_ij of eq (5) in Sigma_fij: [along n (>0 presses), along t], (..., 2), N
    friction: bool  # True: the fingertip rolls on the object; False: it slides
    name: str = ""  # label used in messages, e.g. "11" for finger 1 on object 1

    def __post_init__(self):
        for name in _numbers(self):
            object.__setattr__(self, name, _as_float_array(getattr(self, name), name))
        object.__setattr__(self, "friction", _as_bool(self.friction, "friction"))
        if not isinstance(self.name, str):
            raise GraspError("name", f"must be a string (got {describe(self.name)})")


@dataclass(frozen=True, eq=False)
class Inertia:
    """The mass properties of one object, for its motion (:mod:`graspstab.dynamics`); the paper needs none."""

    mass: np.ndarray  # m_i, (...), kg (> 0)
    moment: np.ndarray  # I_i about the centre of mass, (...), kg m^2 (> 0)
    centre: np.ndarray  # the centre of mass in Sigma_oi, (..., 2), m

    def __post_init__(self):
        for name in _numbers(self):
            object.__setattr__(self, name, _as_float_array(getattr(self, name), name))


_NUMBERS: dict = {}  # record class -> the names of its fields that hold numbers, in order


def _numbers(record) -> tuple:
    """The fields of a record that hold numbers (arrays), in order: what its ``__post_init__`` converts."""
    names = _NUMBERS.get(type(record))
    if names is None:
        names = _NUMBERS[type(record)] = tuple(f.name for f in fields(record) if f.name not in ("friction", "name"))
    return names


@dataclass(frozen=True, eq=False)
class GraspedObject:
    """One grasped object: its contact with the other object, its fingers, and (optionally) its inertia."""

    contact: Contact  # the contact with the other object
    fingers: tuple[Finger, ...] = field(default_factory=tuple)  # the fingers holding it
    inertia: Inertia | None = None  # mass, moment of inertia, centre of mass; None: not given (statics only)

    def __post_init__(self):
        try:
            object.__setattr__(self, "fingers", tuple(self.fingers))
        except TypeError:
            raise GraspError("fingers",
                             f"must be a sequence of Finger records (got {describe(self.fingers)})") from None


@dataclass(frozen=True, eq=False)
class Grasp:
    """Two objects in contact with each other, held by fingers (section 2).

    ``object_friction`` selects the parameterisation of the objects' motion:
    without friction the objects may slide on each other and the motion has the
    five parameters of eq (16); with friction they roll (eq 27) and four remain
    (eq 28).
    """

    objects: tuple[GraspedObject, GraspedObject]  # object 1, object 2
    object_friction: bool  # friction at the contact between the objects

    def __post_init__(self):
        try:
            object.__setattr__(self, "objects", tuple(self.objects))
        except TypeError:
            raise GraspError("objects", f"must be two GraspedObject records (got {describe(self.objects)})") from None
        object.__setattr__(self, "object_friction", _as_bool(self.object_friction, "object_friction"))
        object.__setattr__(self, "_batch_shape", _validate(self))

    @classmethod
    def _unchecked(cls, objects: tuple, object_friction: bool, batch_shape: tuple) -> Grasp:
        """A grasp of records that are already checked (a part of a checked grasp), not validated again."""
        grasp = object.__new__(cls)
        object.__setattr__(grasp, "objects", objects)
        object.__setattr__(grasp, "object_friction", object_friction)
        object.__setattr__(grasp, "_batch_shape", batch_shape)
        return grasp

    # -- shape of the description ---------------------------------------
    @property
    def batch_shape(self) -> tuple[int, ...]:
        """The shape of the batch, () for a single grasp."""
        return self._batch_shape

    @property
    def n_coordinates(self) -> int:
        """The number of independent motion parameters, 5 (eq 16) or 4 (eq 28)."""
        return 4 if self.object_friction else 5

    @property
    def fingers(self) -> list[tuple[int, int, Finger]]:
        """Every finger as (object index 0/1, finger index within the object, Finger)."""
        return [(i, j, f) for i, obj in enumerate(self.objects) for j, f in enumerate(obj.fingers)]

    def finger_label(self, i: int, j: int) -> str:
        """How messages name finger j of object i: its field path and its name.

        Parameters
        ----------
        i : int
            The object, 0 or 1.
        j : int
            The finger's index among that object's fingers.

        Returns
        -------
        str
            ``objects[i].fingers[j]``, followed by ``('name')`` when the
            finger has a name (on one line, :func:`~graspstab.errors.one_line`).
        """
        name = one_line(self.objects[i].fingers[j].name)  # one line: a newline in a name is shown as \n
        return f"objects[{i}].fingers[{j}]" + (f" ('{name}')" if name else "")

    # -- batches ----------------------------------------------------------
    def item(self, index) -> Grasp:
        """One grasp (or a smaller batch) out of a batch, by numpy index.

        Parameters
        ----------
        index : int, slice, tuple or array
            A numpy index into the batch shape ``b`` (every array is
            first broadcast to ``b``).

        Returns
        -------
        Grasp
            A new grasp of copied arrays, of batch shape
            ``np.empty(b)[index].shape`` (``()`` for a full integer
            index), checked again as any new grasp.
        """
        shape = self.batch_shape

        def pick(arr: np.ndarray, vector: bool) -> np.ndarray:
            full = np.broadcast_to(arr, shape + ((2,) if vector else ()))
            return np.array(full[index])

        def pick_record(rec):
            changes = {}
            for f in fields(rec):
                value = getattr(rec, f.name)
                if isinstance(value, np.ndarray):
                    changes[f.name] = pick(value, f.name in _VECTOR_FIELDS)
            return replace(rec, **changes)

        objects = tuple(
            GraspedObject(pick_record(o.contact), tuple(pick_record(f) for f in o.fingers),
                          None if o.inertia is None else pick_record(o.inertia))
            for o in self.objects
        )
        return Grasp(objects, self.object_friction)

    def chunks(self, size: int):
        """Split a large batch into parts of about ``size`` grasps: yields (index, part).

        ``part`` is the grasp restricted to ``batch[index]``; no array is
        copied beyond the part itself.  A batch of at most ``size`` grasps is
        one part, with index ``...``.

        Parameters
        ----------
        size : int
            The most grasps a part holds (at least 1).

        Yields
        ------
        tuple
            ``(index, part)``: ``index`` a tuple of ints and one slice
            over the leading batch axes (``(Ellipsis,)`` for the whole
            batch), ``part`` the Grasp at ``batch[index]``.
        """
        shape = self.batch_shape
        if int(np.prod(shape)) <= size:
            yield (Ellipsis,), self
            return
        k = 0  # the first axis whose trailing block fits in a part
        while int(np.prod(shape[k + 1:])) > size:
            k += 1
        step = max(1, size // int(np.prod(shape[k + 1:])))
        for lead in np.ndindex(*shape[:k]):
            for start in range(0, shape[k], step):
                index = lead + (slice(start, start + step),)
                yield index, self._restricted(index)

    def _restricted(self, index: tuple) -> Grasp:
        """The grasp at batch[index] for an index of ints and one slice (no re-validation)."""
        n = len(self.batch_shape)

        def take(arr: np.ndarray, vector: bool) -> np.ndarray:
            return restrict_array(arr, n, index, 1 if vector else 0)

        def restrict(rec):
            copy = object.__new__(type(rec))  # already checked: skip __post_init__
            for f in fields(rec):
                value = getattr(rec, f.name)
                if isinstance(value, np.ndarray):
                    value = take(value, f.name in _VECTOR_FIELDS)
                object.__setattr__(copy, f.name, value)
            return copy

        objects = tuple(GraspedObject(restrict(o.contact), tuple(restrict(f) for f in o.fingers),
                                      None if o.inertia is None else restrict(o.inertia))
                        for o in self.objects)
        shape = np.broadcast_to(np.empty((), bool), self.batch_shape)[index].shape
        return Grasp._unchecked(objects, self.object_friction, shape)

    # -- the grasp file -----------------------------------------------------
    def to_dict(self) -> dict:
        """The grasp as a grasp-file dictionary; ``load_grasp`` reads it back.

        Only a single grasp (batch shape ``()``) has a file form; pick one out
        of a batch with :meth:`item`.

        Returns
        -------
        dict
            ``{"object_contact": {"friction": ...}, "objects": [...]}``
            with plain floats and lists, in the units of the records
            (SI); GraspError for a batch.
        """
        if self.batch_shape != ():
            raise GraspError(
                "", f"to_dict() needs a single grasp; this one holds a batch of shape "
                f"{self.batch_shape}: pick one with grasp.item(index)")

        def vec(a):
            return [float(x) for x in a]

        def finger_dict(f: Finger) -> dict:
            d = {"name": f.name} if f.name else {}
            d.update(position=vec(f.position), normal=vec(f.normal), curvature=float(f.curvature),
                     finger_curvature=float(f.finger_curvature), stiffness=vec(f.stiffness),
                     force=vec(f.force), friction=f.friction)
            return d

        def object_dict(o: GraspedObject) -> dict:
            d = {"contact": {"position": vec(o.contact.position), "normal": vec(o.contact.normal),
                             "curvature": float(o.contact.curvature)},
                 "fingers": [finger_dict(f) for f in o.fingers]}
            if o.inertia is not None:
                d["inertia"] = {"mass": float(o.inertia.mass), "moment_of_inertia": float(o.inertia.moment),
                                "centre_of_mass": vec(o.inertia.centre)}
            return d

        return {"object_contact": {"friction": self.object_friction},
                "objects": [object_dict(o) for o in self.objects]}


def restrict_array(arr, batch_ndim: int, index: tuple, trailing: int = 0):
    """The part of ``arr`` at batch[index], for an array that broadcasts to a batch of ``batch_ndim`` axes.

    ``index`` holds ints and one slice over the leading batch axes (as
    :meth:`Grasp.chunks` yields them); ``arr`` carries its batch axes last
    (before its own ``trailing`` axes), possibly fewer of them and of size 1,
    and the result broadcasts to the part's shape.  A view, never a copy.

    Parameters
    ----------
    arr : array_like
        An array of the batch (or broadcasting to it), in any unit.
    batch_ndim : int
        The number of axes of the whole batch.
    index : tuple
        Ints and one slice, or ``(Ellipsis,)`` for the whole batch.
    trailing : int
        The array's own axes after the batch (1 for a vector field).

    Returns
    -------
    numpy.ndarray
        The view of ``arr`` at ``batch[index]``; an axis of size 1
        stays (it broadcasts).
    """
    arr = np.asarray(arr)
    if index == (Ellipsis,):  # the whole batch
        return arr
    own = arr.ndim - trailing  # the array's batch axes are the last `own` of batch_ndim
    picks = []
    for axis, pick in enumerate(index):
        if axis < batch_ndim - own:
            continue
        size = arr.shape[axis - (batch_ndim - own)]
        picks.append(pick if size > 1 else (0 if isinstance(pick, int) else slice(None)))
    return arr[tuple(picks)]


_VECTOR_FIELDS = {"position", "normal", "stiffness", "force", "centre"}


def first_bad(mask: np.ndarray, values: np.ndarray) -> str:
    """The first value where mask holds, for a message, with its index in a batch.

    Parameters
    ----------
    mask : numpy.ndarray
        Bool, where a value is wrong; at least one True.
    values : numpy.ndarray
        The field's values, broadcasting to ``mask``'s shape.

    Returns
    -------
    str
        The value (10 significant digits), and, when mask is not 0-d,
        its index into the field's array (components last): "-3 at
        index [4]".
    """
    mask = np.asarray(mask)
    value = f"{float(np.broadcast_to(values, mask.shape)[mask].flat[0]):.10g}"
    return value if mask.ndim == 0 else f"{value} at index {_index(mask)}"


_first_bad = first_bad


def _index(mask: np.ndarray) -> str:
    """The index of the first True of mask (not 0-d), as "[i, j]"."""
    at = np.unravel_index(int(np.argmax(mask)), mask.shape)
    return "[" + ", ".join(str(int(k)) for k in at) + "]"


def _g(x: float) -> str:
    return f"{x:g}"


#: Why each range (the end of each range message).
_LENGTH_WHY = f"graspstab takes grasps up to {_g(MAX_LENGTH / 1e3)} km across"
_CURVATURE_WHY = f"a radius of curvature of at least {_g(1e9 / MAX_CURVATURE)} nm, sharper than no real surface"


class _Stacked(NamedTuple):
    """The numbers of all the fingers of a grasp (or a small batch), stacked (what the checks read)."""

    position: np.ndarray
    normal: np.ndarray
    curvature: np.ndarray
    finger_curvature: np.ndarray
    stiffness: np.ndarray
    force: np.ndarray
    frictionless: np.ndarray  # bool, one per stacked force vector (its finger's)


#: The most numbers per field that :func:`_stacked_fingers` stacks (a larger batch is checked finger by finger).
_STACK_LIMIT = 1 << 16


def _stacked_fingers(objects) -> _Stacked | None:
    """All the fingers of a grasp or a small batch, stacked along a first axis (each field raveled); None
    for a record of another type, few fingers, a field that is not a vector of 2 where it should be, a
    finger whose curvatures do not broadcast, or more than :data:`_STACK_LIMIT` numbers a field.

    Every rule of the checks is elementwise, so the stack passes them exactly when each finger does:
    one pass over all the fingers instead of one per finger.  The rules that read two fields together
    find them aligned: a finger's two curvatures broadcast to one shape, and ``frictionless`` one
    bool per force vector.
    """
    try:
        fingers = [f for o in objects for f in o.fingers]
    except (AttributeError, TypeError):
        return None
    if len(fingers) < 2 or not all(type(f) is Finger for f in fingers):
        return None
    vectors = ("position", "normal", "stiffness", "force")
    sizes = dict.fromkeys(vectors + ("curvature",), 0)  # the numbers of each field, counted before any copy
    for f in fingers:
        if any(getattr(f, name).ndim == 0 or getattr(f, name).shape[-1] != 2 for name in vectors):
            return None
        for name in vectors:
            sizes[name] += getattr(f, name).size
        try:
            both = math.prod(np.broadcast_shapes(f.curvature.shape, f.finger_curvature.shape))
        except ValueError:
            return None
        if both == 0 and f.curvature.size + f.finger_curvature.size:  # broadcast to nothing: a number would
            return None  # vanish from the checks (the finger-by-finger ones check each field whole)
        sizes["curvature"] += both
    if max(sizes.values()) > _STACK_LIMIT:
        return None
    parts = {name: [] for name in _Stacked._fields}
    for f in fingers:
        for name in vectors:
            parts[name].append(getattr(f, name).reshape(-1, 2))
        kc, kf = f.curvature, f.finger_curvature
        if kc.shape != kf.shape:
            kc, kf = np.broadcast_arrays(kc, kf)
        parts["curvature"].append(kc.reshape(-1))
        parts["finger_curvature"].append(kf.reshape(-1))
        parts["frictionless"].append(np.full(len(parts["force"][-1]), not f.friction))
    return _Stacked(*(np.concatenate(parts[name]) for name in _Stacked._fields))


def _single_ok(g: Grasp) -> bool:
    """Whether :func:`_validate` would pass ``g``, decided fast on Python floats, for a single grasp.

    Every rule of ``_validate``, on the floats of a grasp whose numbers are single values and
    whose records are of the model's own types, without inertia: stricter, never looser.
    Anything else (a batch, a subclass, an inertia, a number near a limit where the fast
    norm could round otherwise) makes it say False, and the full checks then name the
    problem or pass the grasp.  A comparison with NaN is False, so a NaN fails every range;
    an infinity fails them too.
    """
    objects = g.objects
    if len(objects) != 2:
        return False
    for obj in objects:
        if type(obj) is not GraspedObject or type(obj.contact) is not Contact or obj.inertia is not None or \
                len(obj.fingers) > MAX_FINGERS:
            return False
        c = obj.contact
        if c.position.shape != (2,) or c.normal.shape != (2,) or c.curvature.shape != ():
            return False
        (px, py), (nx, ny), k = c.position.tolist(), c.normal.tolist(), c.curvature.item()
        # the unit normal to half its tolerance: math.hypot and np.hypot differ by an ulp at most
        if not (abs(px) <= MAX_LENGTH and abs(py) <= MAX_LENGTH and abs(math.hypot(nx, ny) - 1.0) <= 0.5 *
                UNIT_NORMAL_TOL and MIN_CONTACT_CURVATURE <= abs(k) <= MAX_CURVATURE):
            return False
        for f in obj.fingers:
            if type(f) is not Finger or len(f.name) > MAX_NAME or f.curvature.shape != () or \
                    f.finger_curvature.shape != () or f.position.shape != (2,) or f.normal.shape != (2,) or \
                    f.stiffness.shape != (2,) or f.force.shape != (2,):
                return False
            (px, py), (nx, ny) = f.position.tolist(), f.normal.tolist()
            (kx, ky), (fx, fy) = f.stiffness.tolist(), f.force.tolist()
            kc, kf = f.curvature.item(), f.finger_curvature.item()
            lo, hi = STIFFNESS_RANGE
            if not (abs(px) <= MAX_LENGTH and abs(py) <= MAX_LENGTH and
                    abs(math.hypot(nx, ny) - 1.0) <= 0.5 * UNIT_NORMAL_TOL and
                    abs(kc) <= MAX_CURVATURE and abs(kf) <= MAX_CURVATURE and
                    lo <= kx <= hi and lo <= ky <= hi and 0.0 < kx and 0.0 < ky and
                    0.0 <= fx <= MAX_FORCE and abs(fy) <= MAX_FORCE and
                    kc + kf >= MIN_CURVATURE_SUM and (kc != 0.0 or kf != 0.0)):
                return False
            if not f.friction and not abs(fy) <= 0.5 * TANGENTIAL_FORCE_TOL * math.hypot(fx, fy):
                return False
    return objects[0].contact.curvature.item() + objects[1].contact.curvature.item() > 0.0


def _validate(g: Grasp) -> tuple[int, ...]:
    """Check what the model needs of a grasp; return its batch shape.

    The JSON schema (``grasp.schema.json``) checks the form of a grasp file;
    this checks what a schema cannot express, for files and for grasps made in
    Python alike: finite numbers, vectors of two components, unit normals,
    positive stiffness, a non-zero curvature at the contact between the
    objects (eq 6 turns each object about its centre of curvature there),
    finger contacts that touch at one point (a flat object face or a flat
    fingertip, but not both: that is a line contact), and no tangential force
    on a frictionless finger (it would slide away: no equilibrium).  Every
    number must besides lie in the range of a real grasp (:data:`MAX_LENGTH`,
    :data:`MAX_CURVATURE`, :data:`MIN_CONTACT_CURVATURE`, :data:`MIN_CURVATURE_SUM`,
    :data:`STIFFNESS_RANGE`, :data:`MAX_FORCE`, :data:`MASS_RANGE`, :data:`MOMENT_RANGE`), and an
    object holds at most :data:`MAX_FINGERS` fingers, each named in at most :data:`MAX_NAME` characters.
    A single grasp that :func:`_single_ok` passes (the same rules, on floats) is not checked again.
    """
    if _single_ok(g):
        return ()
    return _validate_fully(g)


def _validate_fully(g: Grasp) -> tuple[int, ...]:
    """:func:`_validate`'s checks, every one in numpy (the reference: they name the problem)."""
    if len(g.objects) != 2:
        raise GraspError("objects", f"must hold exactly two objects (got {len(g.objects)})")
    shapes = []

    def check_vector(arr, path):
        if arr.ndim == 0 or arr.shape[-1] != 2:
            raise GraspError(path, f"must be a vector of 2 numbers (got shape {arr.shape})")
        shapes.append(arr.shape[:-1])

    def check_finite(arr, path):
        if not np.isfinite(arr).all():
            bad = ~np.isfinite(arr)
            at = "" if arr.ndim == 0 else f" at index {_index(bad)}"
            raise GraspError(path, f"must be a finite number (got {arr[bad].flat[0]}{at})")

    def check_normal(arr, path):
        length = np.hypot(arr[..., 0], arr[..., 1])
        bad = np.abs(length - 1.0) > UNIT_NORMAL_TOL
        if (bad).any():
            raise GraspError(path, f"must be a unit vector (got length {_first_bad(bad, length)})")

    def check_curvature(arr, path, flat_allowed: bool):
        if not flat_allowed and (arr == 0.0).any():
            raise GraspError(
                path, "curvature 0 (a flat surface) at the contact between the objects is outside the "
                "model: eq (6) moves each object about the centre of its circle of curvature there, which "
                "a flat surface does not have, and two flats in contact cannot roll on each other")
        check_at_most(arr, path, MAX_CURVATURE, "1/m", _CURVATURE_WHY)
        if not flat_allowed:
            bad = np.abs(arr) < MIN_CONTACT_CURVATURE
            if (bad).any():
                raise GraspError(
                    path, f"abs(curvature) must be at least {_g(MIN_CONTACT_CURVATURE)} 1/m, a radius of at most "
                    f"{_g(1e-3 / MIN_CONTACT_CURVATURE)} km (got {_first_bad(bad, arr)} 1/m): eq (6) turns each "
                    "object about its centre of curvature, 1/curvature away, which must stay a finite length "
                    "(a flat contact between the objects is outside the model)")
        shapes.append(arr.shape)

    def check_at_most(arr, path, limit, unit, why):
        bad = np.abs(arr) > limit
        if (bad).any():
            raise GraspError(path, f"must lie within +-{_g(limit)} {unit} (got {_first_bad(bad, arr)} {unit}): {why}")

    def check_between(arr, path, lohi, unit, why):
        bad = (arr < lohi[0]) | (arr > lohi[1])
        if (bad).any():
            raise GraspError(path, f"must be between {_g(lohi[0])} and {_g(lohi[1])} {unit} "
                             f"(got {_first_bad(bad, arr)} {unit}): {why}")

    def check_finger(f, base, frictionless):
        """The numbers of finger f (or of the fingers stacked, with frictionless one bool each), named base."""
        for name in ("position", "normal", "curvature", "finger_curvature", "stiffness", "force"):
            check_finite(getattr(f, name), f"{base}.{name}")
        for name in ("position", "normal", "stiffness", "force"):
            check_vector(getattr(f, name), f"{base}.{name}")
        check_normal(f.normal, f"{base}.normal")
        check_at_most(f.position, f"{base}.position", MAX_LENGTH, "m", _LENGTH_WHY)
        check_curvature(f.curvature, f"{base}.curvature", flat_allowed=True)
        check_curvature(f.finger_curvature, f"{base}.finger_curvature", flat_allowed=True)
        if (f.stiffness <= 0).any():
            raise GraspError(f"{base}.stiffness",
                             f"must be > 0 (got {_first_bad(f.stiffness <= 0, f.stiffness)})")
        check_between(f.stiffness, f"{base}.stiffness", STIFFNESS_RANGE, "N/m",
                      "from a hair spring to far stiffer than any real contact (steel on steel: about 1e9 N/m)")
        if (f.force[..., 0] < 0).any():
            fx = f.force[..., 0]
            raise GraspError(f"{base}.force",
                             f"force[0] = {_first_bad(fx < 0, fx)} < 0 would pull the object; "
                             "a fingertip can only press (force[0] >= 0)")
        check_at_most(f.force, f"{base}.force", MAX_FORCE, "N", "far beyond what any grasp presses with")
        both_flat = (f.curvature == 0) & (f.finger_curvature == 0)
        if (both_flat).any():
            raise GraspError(
                base, "a flat fingertip on a flat face (curvature = finger_curvature = 0) is a line "
                "contact: the object cannot turn against the non-rotating fingertip, and the Hessian "
                "grows without bound as both curvatures tend to 0; it is outside the point-contact model")
        total = f.curvature + f.finger_curvature
        if (total <= 0).any():
            raise GraspError(
                base, f"curvature + finger_curvature = {_first_bad(total <= 0, total)} <= 0: "
                "the fingertip cannot touch the object at a single point")
        if (total < MIN_CURVATURE_SUM).any():
            raise GraspError(
                base, f"curvature + finger_curvature = {_first_bad(total < MIN_CURVATURE_SUM, total)} 1/m is "
                f"below {_g(MIN_CURVATURE_SUM)} 1/m: the two surfaces are flat together to within a radius of "
                f"{_g(1e-3 / MIN_CURVATURE_SUM)} km, a line contact in all but name (the Hessian grows as "
                "1/(curvature + finger_curvature))")
        if np.any(frictionless):  # a bool, or one per stacked finger
            ft, fn = np.abs(f.force[..., 1]), np.hypot(f.force[..., 0], f.force[..., 1])
            bad = (ft > TANGENTIAL_FORCE_TOL * fn) & frictionless
            if (bad).any():
                raise GraspError(
                    f"{base}.force",
                    f"a frictionless finger cannot carry a tangential force (force[1] = "
                    f"{_first_bad(bad, f.force[..., 1])}): it would slide, so there is no "
                    "equilibrium")

    stacked = _stacked_fingers(g.objects)
    if stacked is not None:  # all the fingers' numbers checked together, each rule once for all
        known = len(shapes)
        try:
            check_finger(stacked, "fingers", stacked.frictionless)
        except GraspError:
            stacked = None  # one is wrong: the finger-by-finger checks below name it
        del shapes[known:]  # the stacked arrays' shapes are not the batch's: each finger's are added below
    for i, obj in enumerate(g.objects):
        if not isinstance(obj, GraspedObject):
            raise GraspError(f"objects[{i}]", f"must be a GraspedObject (got {describe(obj)})")
        if not isinstance(obj.contact, Contact):
            raise GraspError(f"objects[{i}].contact", f"must be a Contact (got {describe(obj.contact)})")
        if len(obj.fingers) > MAX_FINGERS:
            raise GraspError(f"objects[{i}].fingers", f"at most {MAX_FINGERS} fingers per object (got "
                             f"{len(obj.fingers)}): a hand has at most a few dozen contacts")
        c = obj.contact
        base = f"objects[{i}].contact"
        for name in ("position", "normal", "curvature"):
            check_finite(getattr(c, name), f"{base}.{name}")
        check_vector(c.position, f"{base}.position")
        check_vector(c.normal, f"{base}.normal")
        check_normal(c.normal, f"{base}.normal")
        check_at_most(c.position, f"{base}.position", MAX_LENGTH, "m", _LENGTH_WHY)
        check_curvature(c.curvature, f"{base}.curvature", flat_allowed=False)
        if obj.inertia is not None:
            m, base = obj.inertia, f"objects[{i}].inertia"
            if not isinstance(m, Inertia):
                raise GraspError(base, f"must be an Inertia or None (got {describe(m)})")
            for name, label in (("mass", "mass"), ("moment", "moment_of_inertia"), ("centre", "centre_of_mass")):
                check_finite(getattr(m, name), f"{base}.{label}")
            check_vector(m.centre, f"{base}.centre_of_mass")
            check_at_most(m.centre, f"{base}.centre_of_mass", MAX_LENGTH, "m", _LENGTH_WHY)
            for name, label, unit, lohi in (("mass", "mass", "kg", MASS_RANGE),
                                            ("moment", "moment_of_inertia", "kg m^2", MOMENT_RANGE)):
                value = getattr(m, name)
                if (value <= 0).any():
                    raise GraspError(f"{base}.{label}", f"must be > 0 {unit} (got {_first_bad(value <= 0, value)})")
                check_between(value, f"{base}.{label}", lohi, unit, "far beyond any grasped object")
                shapes.append(value.shape)
        for j, f in enumerate(obj.fingers):
            base = f"objects[{i}].fingers[{j}]"
            if not isinstance(f, Finger):
                raise GraspError(base, f"must be a Finger (got {describe(f)})")
            if len(f.name) > MAX_NAME:
                raise GraspError(f"{base}.name", f"at most {MAX_NAME} characters (got {len(f.name)})")
            if stacked is None:
                check_finger(f, base, not f.friction)
            else:  # its numbers were checked in the stack; its shapes make the batch's
                shapes += [getattr(f, name).shape[:-1] for name in ("position", "normal", "stiffness", "force")]
                shapes += [f.curvature.shape, f.finger_curvature.shape]
    total = g.objects[0].contact.curvature + g.objects[1].contact.curvature
    if (total <= 0).any():
        raise GraspError(
            "objects[0].contact.curvature + objects[1].contact.curvature",
            f"= {_first_bad(total <= 0, total)} <= 0: the objects cannot touch at a single point")
    try:
        return tuple(int(n) for n in np.broadcast_shapes(*shapes))
    except ValueError:
        raise GraspError("", f"the arrays of this batch do not broadcast together (shapes {shapes})") from None


from .args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
