# Series: exact terms, arithmetic, calculus, evaluation with broadcasting, SymPy.
import fractions
import math

import numpy as np
import pytest

import deprit


def test_len_iteration_and_text(duffing4):
    H1 = duffing4["H_1"]
    assert len(H1) == len(list(H1)) > 0
    for coef, exps, trig, mults in H1:
        assert isinstance(coef, fractions.Fraction)
        assert len(exps) == len(H1.symbols) and len(mults) == len(H1.angles)
        assert trig in ("cos", "sin")
    assert H1.symbols == ("J", "beta") and H1.angles == ("theta",)
    assert "beta" in str(H1)
    assert repr(H1).startswith("<deprit.Series, %d terms" % len(H1))
    assert H1._repr_latex_().startswith("$") and H1._repr_latex_().endswith("$")


def test_arithmetic(duffing4):
    H0, H1 = duffing4["H_0"], duffing4["H_1"]
    assert (H0 + H1) - H1 == H0
    assert H1 * 2 == H1 + H1
    assert 2 * H1 == H1 + H1
    assert (H1 * fractions.Fraction(1, 3)) * 3 == H1
    assert H1 / 4 * 4 == H1
    assert -H1 + H1 == 0
    assert H0 * H0 == H0 * H0
    assert len(H0 * H0) == 1
    assert (H0 + 1) - 1 == H0
    assert 1 - H0 == -(H0 - 1)
    with pytest.raises(TypeError):
        H0 + 1.5
    with pytest.raises(TypeError):
        H0 + "J"
    other = deprit.generate(deprit.models.pendulum(), 1, progress=False)["H_0"]
    with pytest.raises(ValueError, match="symbol sets"):
        H0 + other


def test_calculus(duffing4):
    H1 = duffing4["H_1"]
    K1 = duffing4["K1_1"]
    # The average over theta of beta J^2 sin^4 = 3/8 beta J^2.
    assert H1.average("theta") == K1
    assert list(K1) == [(fractions.Fraction(3, 8), (2, 1), "cos", (0,))]
    dJ = K1.diff("J")
    assert list(dJ) == [(fractions.Fraction(3, 4), (1, 1), "cos", (0,))]
    assert K1.diff("theta") == 0
    H0 = duffing4["H_0"]
    # {H_0, W} = dH_0/dtheta dW/dJ - dH_0/dJ dW/dtheta = -dW/dtheta.
    W = duffing4["W1_1"]
    assert deprit.poisson_bracket(H0, W) == -W.diff("theta")
    assert H0.poisson_bracket(W) == -W.diff("theta")
    with pytest.raises(ValueError):
        H1.diff("nope")
    with pytest.raises(ValueError):
        H1.average("J")


def test_state_function_chain_rule(attitude4):
    H0 = attitude4["H_0"]
    # d/dN of -1/2 (a1 - a3) M^2 cJ^2 with dcJ/dN = 1/M: -(a1 - a3) M cJ.
    d = H0.diff("N")
    s = d(M=2.0, N=0, L=0, n=0, kappa=0, a1=0.5, a3=0.25, cI=0, sI=1, cJ=0.6, sJ=0.8, ell=0, mu=0, nu=0)
    assert d.symbols == H0.symbols
    assert s == pytest.approx(-(0.5 - 0.25) * 2.0 * 0.6)


def test_evaluation_broadcasts(duffing4):
    H1 = duffing4["H_1"]
    v = H1(J=1.5, beta=0.1, theta=0.3)
    assert isinstance(v, float)
    assert v == pytest.approx(0.1 * 1.5**2 * math.sin(0.3)**4)
    theta = np.linspace(0, 1, 7)
    J = np.array([[1.0], [2.0]])
    out = H1(J=J, beta=0.1, theta=theta)
    assert out.shape == (2, 7)
    np.testing.assert_allclose(out, 0.1 * J**2 * np.sin(theta)**4, rtol=1e-14, atol=1e-16)
    assert H1(J=[1.0, 2.0], beta=0.5, theta=0.0).shape == (2,)
    assert H1(J=np.ones((3, 1, 4)), beta=np.ones(5)[:, None], theta=0.2).shape == (3, 5, 4)
    assert H1(J=np.ones(0), beta=0.1, theta=0.1).shape == (0,)
    with pytest.raises(ValueError, match="shape mismatch|broadcast"):
        H1(J=np.ones(3), beta=0.1, theta=np.ones(4))
    with pytest.raises(ValueError, match="no value for 'theta'"):
        H1(J=1.0, beta=0.1)
    with pytest.raises(ValueError, match="'x' is not a symbol"):
        H1(J=1.0, beta=0.1, theta=0.1, x=2)
    with pytest.raises(ValueError, match="not finite"):
        H1(J=np.array([1.0, np.nan]), beta=0.1, theta=0.1)


def test_to_sympy_K1_2_is_the_papers_K02(attitude4):
    sympy = pytest.importorskip("sympy")
    kappa, cI, sI, cJ, sJ, ell = sympy.symbols("kappa cI sI cJ sJ ell")
    # (3.5): K_{0,2} = 2! kappa/4 (1 - 3 cos^2 J')(1 - 3 cos^2 I' - 3 sin^2 I' cos 2 ell'), typed by hand.
    paper = 2 * kappa / 4 * (1 - 3 * cJ**2) * (1 - 3 * cI**2 - 3 * sI**2 * sympy.cos(2 * ell))
    ours = attitude4["K1_2"].to_sympy()
    difference = sympy.expand((ours - paper).subs({sI: sympy.sqrt(1 - cI**2), sJ: sympy.sqrt(1 - cJ**2)}))
    assert difference == 0
    assert attitude4["K1_2"].to_sympy().free_symbols <= {kappa, cI, sI, cJ, sJ, ell}
