"""The element momentum balance (Sousa & Azevedo Eq. 5, 6, 7) on single layers with known answers."""
import math

import numpy as np
import pytest

from coupled_grate.bed.continuum.elements import face_masses, horizontal_fluxes, layer_accelerations

G = 9.81


def solve_layer(m, u, drive, fric):
    n = len(m)
    arrays = [np.zeros(n) for _ in range(9)]
    acc, astar, lower, diag, upper, rhs, work, prev = arrays[:8]
    locked, held = np.zeros(n, bool), np.zeros(n, bool)
    it = layer_accelerations(np.asarray(m, float), np.asarray(u, float), np.asarray(drive, float),
                             np.asarray(fric, float), acc, astar, locked, held, lower, diag, upper,
                             rhs, work, prev)
    return acc, astar, locked, it


def test_static_yield_and_sliding_block():
    """A single volume: at rest below mu g_n, a = g (sin - mu cos) above (Eq. 5 + 6)."""
    theta = math.radians(30.0)
    for mu in (0.5, 0.7):                       # tan 30 = 0.577
        drive, fric = G * math.sin(theta), mu * G * math.cos(theta)
        acc, _, _, _ = solve_layer([0.0, 1.0], [0.0, 0.0], [0.0, drive], [0.0, fric])
        expected = max(0.0, G * (math.sin(theta) - mu * math.cos(theta)))
        assert acc[1] == pytest.approx(expected, abs=1e-14)


def test_uniform_layer_moves_as_a_slab():
    n = 12
    m = np.full(n, 2.0)
    m[0] = 1.0                                  # the half volume at the back wall
    acc, _, _, _ = solve_layer(m, np.ones(n) * 0.1, np.full(n, 3.0), np.full(n, 1.0))
    assert np.allclose(acc[1:], 2.0, rtol=0, atol=1e-13)


def test_compression_is_internal_and_one_sided():
    """Eq. 7a/7b forces are equal and opposite (total force = sum m a*) and act only where the
    upstream neighbour would be faster; faces in tension carry nothing."""
    rng = np.random.default_rng(3)
    for _ in range(50):
        n = 20
        m = rng.uniform(0.1, 2.0, n)
        u = rng.uniform(0.05, 0.5, n)           # all moving downhill: no resting elements
        drive = rng.uniform(0.0, 6.0, n)
        fric = rng.uniform(0.0, 3.0, n)
        acc, astar, locked, it = solve_layer(m, u, drive, fric)
        assert it < 60
        free = slice(1, n)                      # index 0 is the back wall (held at rest)
        total_free = np.sum(m[free] * astar[free])
        wall_force = 0.5 * (m[0] + m[1]) * (0.0 - acc[1]) if acc[1] < 0 else 0.0
        assert np.sum(m[free] * acc[free]) == pytest.approx(total_free + wall_force, rel=1e-12, abs=1e-12)
        # Eq. 5 + 7 hold with the final active set
        for j in range(1, n):
            fw = 0.5 * (m[j - 1] + m[j]) * (acc[j - 1] - acc[j]) if acc[j - 1] > acc[j] else 0.0
            fe = 0.5 * (m[j + 1] + m[j]) * (acc[j] - acc[j + 1]) if j + 1 < n and acc[j] > acc[j + 1] else 0.0
            assert m[j] * acc[j] == pytest.approx(m[j] * astar[j] + fw - fe, rel=1e-10, abs=1e-12)


def test_resting_element_is_not_pushed_backwards():
    """Friction is a reaction: a volume yielding from rest never moves against its yield direction."""
    m = np.array([0.5, 1.0, 0.01])
    acc, _, locked, _ = solve_layer(m, [0.0, 0.0, 0.3], [0.0, 4.4, 3.2], [0.0, 4.33, 4.33])
    assert acc[1] >= 0.0


def test_upwind_fluxes_conserve_mass():
    ny, nx = 3, 6
    rng = np.random.default_rng(0)
    fill = rng.uniform(0, 1, (ny, nx))
    u = rng.uniform(-0.2, 0.4, (ny, nx + 1))
    u[:, 0] = 0.0
    flux = np.zeros((ny, nx + 1))
    horizontal_fluxes(u, fill, 2.0, 0.01, flux)
    assert np.all(flux[:, 0] == 0.0) and np.all(flux[:, -1] >= 0.0)
    dm = flux[:, :-1] - flux[:, 1:]              # what each element gains
    assert dm.sum() == pytest.approx(-flux[:, -1].sum(), abs=1e-15)


def test_face_masses_halve_their_neighbours():
    m = np.zeros(5)
    face_masses(np.array([1.0, 0.5, 0.0, 0.25]), 2.0, m)
    np.testing.assert_allclose(m, [1.0, 1.5, 0.5, 0.25, 0.25])
