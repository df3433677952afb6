"""deprit: Deprit's Lie-transform method for perturbation problems, from Python.

The engine is the C++ library (the extension module ``deprit._deprit``); this package gives
it a Pythonic surface (docs/python.md)::

    import numpy as np
    import deprit

    model = deprit.models.duffing()
    theory = deprit.generate(model, 4)          # progress on stderr, Ctrl-C interrupts
    K = theory["K1_2"]                          # an exact Series
    for coef, exponents, trig, multipliers in K:
        print(coef, exponents, trig, multipliers)
    p = deprit.Propagator(theory, {"beta": 0.1}, {"theta": 0.3, "J": 1.0})
    x = p.states(np.linspace(0, 10, 101))       # one row per time: angles, then momenta

Errors are ValueError (bad input, a model or theory file that does not parse), OSError (a
file that cannot be read or written) and KeyError (an unknown series name), with deprit's
one-line messages.
"""

import fractions as _fractions
import os as _os
import sys as _sys

from . import _deprit
from . import _paths
from ._deprit import Model

__all__ = [
    "Model", "Series", "Theory", "Propagator", "load_model", "load_theory", "generate",
    "poisson_bracket", "models",
]


def load_model(path):
    """Reads a deprit-model-1 file (docs/models.md) and returns its Model.

    ValueError "file:line:column: message" for a model that does not parse or is
    inconsistent; OSError for a file that cannot be read.
    """
    return _deprit._read_model_file(_os.fspath(path))


def _models_dir():
    here = _os.path.dirname(_os.path.abspath(__file__))
    candidates = []
    if _os.environ.get("DEPRIT_MODELS_DIR"):
        candidates.append(_os.environ["DEPRIT_MODELS_DIR"])
    candidates.append(_os.path.normpath(_os.path.join(here, _paths.MODELS_RELATIVE)))
    candidates.append(_paths.SOURCE_MODELS)
    for c in candidates:
        if _os.path.isfile(_os.path.join(c, "attitude.toml")):
            return c
    raise OSError("deprit: cannot find the shipped models (looked in " + ", ".join(candidates) +
                  "; set DEPRIT_MODELS_DIR)")


class _Models:
    """The models shipped with deprit (models/*.toml, installed in share/deprit/models)."""

    def directory(self):
        """The directory of the shipped model files."""
        return _models_dir()

    def path(self, name):
        """The path of the shipped model `name` (e.g. "duffing")."""
        return _os.path.join(_models_dir(), name + ".toml")

    def load(self, name):
        """The shipped model `name` (e.g. "pendulum")."""
        return load_model(self.path(name))

    def attitude(self):
        """The paper's problem: the attitude of a triaxial rigid body (models/attitude.toml)."""
        return self.load("attitude")

    def pendulum(self):
        """The pendulum (models/pendulum.toml)."""
        return self.load("pendulum")

    def duffing(self):
        """The Duffing oscillator, one pair (models/duffing.toml)."""
        return self.load("duffing")


models = _Models()


def _is_scalar(x):
    return isinstance(x, (int, _fractions.Fraction)) and not isinstance(x, bool)


class Series:
    """An exact Poisson series: a finite sum of rational * monomial * cos|sin(angles).

    ``len(s)`` is its number of terms; iterating gives each term as
    ``(Fraction, exponents, "cos"|"sin", multipliers)``, the exponents one per symbol of
    ``s.symbols`` and the multipliers one per angle of ``s.angles``. Series add, subtract and
    multiply with each other and with ints and Fractions; ``s(**values)`` evaluates it with
    NumPy broadcasting.
    """

    __slots__ = ("_s",)

    def __init__(self, impl):
        if not isinstance(impl, _deprit.Series):
            raise TypeError("Series are made by deprit (a theory's series, or their combinations)")
        self._s = impl

    @property
    def symbols(self):
        """The symbol names (momenta, parameters, state functions), in exponent order."""
        return tuple(self._s.symbols)

    @property
    def angles(self):
        """The angle names, in multiplier order."""
        return tuple(self._s.angles)

    def terms(self):
        """The terms as a list of (Fraction, exponents tuple, "cos"|"sin", multipliers tuple)."""
        return self._s._terms()

    def __len__(self):
        return len(self._s)

    def __iter__(self):
        return iter(self._s._terms())

    def __bool__(self):
        return len(self._s) != 0

    def __add__(self, other):
        if isinstance(other, Series):
            return Series(self._s._add(other._s))
        if _is_scalar(other):
            return Series(self._s._shift(other))
        return NotImplemented

    __radd__ = __add__

    def __sub__(self, other):
        if isinstance(other, Series):
            return Series(self._s._sub(other._s))
        if _is_scalar(other):
            return Series(self._s._shift(-other))
        return NotImplemented

    def __rsub__(self, other):
        if _is_scalar(other):
            return Series(self._s._neg()._shift(other))
        return NotImplemented

    def __mul__(self, other):
        if isinstance(other, Series):
            return Series(self._s._mul(other._s))
        if _is_scalar(other):
            return Series(self._s._scale(other))
        return NotImplemented

    __rmul__ = __mul__

    def __truediv__(self, other):
        if _is_scalar(other):
            if other == 0:
                raise ZeroDivisionError("division of a series by zero")
            return Series(self._s._scale(1 / _fractions.Fraction(other)))
        return NotImplemented

    def __neg__(self):
        return Series(self._s._neg())

    def __pos__(self):
        return self

    def __eq__(self, other):
        if isinstance(other, Series):
            return self._s._eq(other._s)
        if _is_scalar(other):
            return self._s._eq(self._s._sub(self._s)._shift(other))
        return NotImplemented

    __hash__ = None

    def poisson_bracket(self, other):
        """{self, other} = sum over the canonical pairs of df/dq dg/dp - df/dp dg/dq.

        The pairs and the state functions' derivatives are the model's: ValueError for a
        series whose theory has no model.
        """
        if not isinstance(other, Series):
            raise TypeError("the Poisson bracket of two Series")
        return Series(self._s._bracket(other._s))

    def diff(self, symbol):
        """The partial derivative with respect to an angle or a symbol.

        For a momentum of the model, with the chain rule through the state functions (as the
        bracket does); for any other symbol, treating the symbols as independent.
        """
        return Series(self._s._diff(str(symbol)))

    def average(self, angle):
        """The average over one angle: the terms free of it."""
        return Series(self._s._average(str(angle)))

    def __call__(self, **values):
        """The value at the given symbols and angles (radians), every one named.

        Arrays broadcast against each other as in NumPy; the result has the broadcast shape
        (a float when every value is a scalar). ValueError for a missing or unknown name, a
        non-finite value or a zero symbol with a negative power.
        """
        return self._s._evaluate(values)

    def to_sympy(self):
        """The series as a SymPy expression (needs SymPy), exactly."""
        import sympy
        syms = [sympy.Symbol(n) for n in self.symbols]
        angs = [sympy.Symbol(n) for n in self.angles]
        total = sympy.Integer(0)
        for coef, exps, trig, mults in self:
            term = sympy.Rational(coef.numerator, coef.denominator)
            for x, e in zip(syms, exps):
                if e:
                    term *= x ** e
            arg = sum((m * a for a, m in zip(angs, mults) if m), sympy.Integer(0))
            if trig == "sin":
                term *= sympy.sin(arg)
            elif arg != 0:
                term *= sympy.cos(arg)
            total += term
        return total

    def latex(self):
        """The series in LaTeX (math mode, without delimiters)."""
        return self._s._latex()

    def _repr_latex_(self):
        return "$" + self._s._latex() + "$"

    def __str__(self):
        return self._s._text()

    def __repr__(self):
        text = self._s._text()
        if len(text) > 400:
            text = text[:400] + " ..."
        return "<deprit.Series, %d terms: %s>" % (len(self), text)


def poisson_bracket(f, g):
    """{f, g} = sum over the canonical pairs of df/dq dg/dp - df/dp dg/dq (Series.poisson_bracket)."""
    return f.poisson_bracket(g)


class Theory:
    """A theory: the named series of deprit generate (H_m, K<s>_m, W<s>_m, n_<angle>,
    rate_<coordinate>, T<s>_direct_/T<s>_inverse_<coordinate>), with its order, gauge and
    model. ``theory["K1_2"]`` is a Series (KeyError for an unknown name)."""

    __slots__ = ("_t",)

    def __init__(self, impl):
        self._t = impl

    def names(self):
        """The series' names, in the file's order."""
        return list(self._t.names())

    def __getitem__(self, name):
        s = self._t._get(str(name))
        if s is None:
            raise KeyError(name)
        return Series(s)

    def __contains__(self, name):
        return self._t._get(str(name)) is not None

    def __iter__(self):
        return iter(self.names())

    def __len__(self):
        return len(self._t.names())

    def save(self, path):
        """Writes the theory as a deprit-series-1 file (theory.json), atomically."""
        self._t._save(_os.fspath(path))

    def latex(self, path=None):
        """The LaTeX document of the theory (deprit latex): written to `path` when given,
        returned as a string otherwise."""
        text = self._t._latex_document()
        if path is None:
            return text
        with open(_os.fspath(path), "w", encoding="utf-8") as f:
            f.write(text)
        return None

    def latex_equation(self, name):
        """One series as its equation, in the document's notation."""
        return self._t._latex_equation(str(name))

    @property
    def order(self):
        """The order N of the theory (None when the file does not say)."""
        v = self._t._property("order")
        return int(v) if v else None

    @property
    def gauge(self):
        """The generator gauge ("zero-mean", or a model's named choice)."""
        return self._t._property("gauge") or None

    @property
    def model(self):
        """The Model the theory was made from (None for a file without a "model" property)."""
        return self._t._model()

    def __repr__(self):
        m = self.model
        return "<deprit.Theory of %s, order %s, gauge %s, %d series>" % (
            repr(m.name) if m else "an unknown model", self.order, self.gauge, len(self))


def load_theory(path):
    """Reads a deprit-series-1 theory file (deprit generate's theory.json)."""
    return Theory(_deprit._load_theory(_os.fspath(path)))


def _stderr_progress(model):
    angles = model.plan

    def report(stage, order, terms, seconds):
        _sys.stderr.write("deprit: stage %d (%s), order %d: %d terms, %.3f s\n"
                          % (stage, angles[stage - 1], order, terms, seconds))
        _sys.stderr.flush()
    return report


def generate(model, order, transforms=True, gauge="zero-mean", progress=None):
    """The theory of order `order` of a Model (deprit generate --model).

    transforms: also compute the transformation equations (needed by Propagator).
    gauge: "zero-mean" or one of model.gauges.
    progress: None reports each stage's orders on stderr as the CLI does; False is quiet; a
    callable is called as progress(stage, order, terms, seconds). The computation runs
    without the GIL; Ctrl-C (KeyboardInterrupt) or an exception of the callback stops it at
    the next order.
    """
    if isinstance(model, (str, _os.PathLike)):
        model = load_model(model)
    if not isinstance(model, Model):
        raise TypeError("generate: expected a deprit.Model (deprit.load_model, deprit.models)")
    if isinstance(order, bool) or not isinstance(order, int):
        raise TypeError("generate: the order is an int")
    if progress is None:
        callback = _stderr_progress(model)
    elif progress is False:
        callback = None
    elif callable(progress):
        callback = progress
    else:
        raise TypeError("generate: progress is None, False or a callable")
    return Theory(_deprit._generate(model, order, bool(transforms), str(gauge), callback))


class Propagator:
    """The analytic propagation of a theory (deprit propagate --model).

    Propagator(theory, params, state): params maps each parameter of the model to its value,
    state each angle and momentum to its osculating value at t = 0. The theory must have its
    transformations (generate(..., transforms=True)) and its model.
    method: "newton" (the default) or "series", the mean state's computation.
    """

    __slots__ = ("_p",)

    def __init__(self, theory, params, state, method="newton"):
        if not isinstance(theory, Theory):
            raise TypeError("Propagator: expected a deprit.Theory")
        if method not in ("newton", "series"):
            raise ValueError("Propagator: method is 'newton' or 'series', not %r" % (method,))
        params = [(str(k), float(v)) for k, v in dict(params).items()]
        state = [(str(k), float(v)) for k, v in dict(state).items()]
        self._p = _deprit._propagator(theory._t, params, state, method == "series")

    @property
    def columns(self):
        """The names of the state's columns: the angles, then the momenta, in pair order."""
        return list(self._p.columns)

    @property
    def mean(self):
        """The mean state at t = 0 (a NumPy array, in the order of columns)."""
        return self._p.mean

    @property
    def frequencies(self):
        """The secular frequencies dq/dt of the angles at the mean state."""
        return self._p.frequencies

    def states(self, times, secular=False):
        """The osculating states at the given times (secular: the mean ones).

        An array of times of shape S gives an array of shape S + (2P,), one row per time.
        ValueError when a state leaves the model's domain or is not finite.
        """
        return self._p.states(times, bool(secular))

    def state(self, t, secular=False):
        """The state at one time, a 1-d array."""
        return self._p.states([float(t)], bool(secular))[0]

    def __repr__(self):
        return "<deprit.Propagator %s>" % (", ".join(self.columns),)
