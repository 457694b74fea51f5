"""The pose bundle's analytic Jacobian against central differences of its own residuals, and the
symmetric sparse solve against a dense one; the lens model selection's rule."""

from dataclasses import replace

import numpy as np
from scipy import sparse

from uavmosaic.core.camera.model import Camera
from uavmosaic.core.mosaic import bundle, intrinsics
from uavmosaic.core.mosaic.placement import rotation_partials, rotations, sparse_solve


def _problem(rng, nf=5, m=60, n_prior=8):
    cam = Camera(640, 480, 500.0, 500.0, 322.0, 236.0, k1=-0.05)
    ci = rng.integers(0, nf, m)
    cj = (ci + rng.integers(1, nf, m)) % nf
    pix = lambda n: np.c_[rng.uniform(0, 640, n), rng.uniform(0, 480, n)]
    empty = np.zeros((0, 3))
    pb = bundle._PoseProblem(cam, pix(m), pix(m), ci, cj, empty, empty, rng.integers(0, nf, n_prior), pix(n_prior),
                             empty, rng.normal(0, 20, (n_prior, 2)), rng.uniform(1, 5, n_prior), np.zeros(0, int),
                             np.zeros(0), np.zeros(0), 1.0, 2.0, np.zeros((nf, 2)), np.full(nf, 0.05),
                             np.zeros((0, 2)), np.zeros(0), 1.0, 0.5, None, None,
                             rng.random(n_prior) < 0.5, False).with_camera(cam)
    q = np.c_[rng.normal(0, 30, (nf, 2)), rng.uniform(60, 100, nf), rng.uniform(-3, 3, nf),
              rng.normal(0, 0.2, (nf, 2))]
    return pb, q


def _numeric(fn, q, frames, eps=1e-6):
    """Central differences of fn(q) (N, 2) by each pose parameter of the row's frame in `frames`."""
    out = np.zeros((len(frames), 2, q.shape[1]))
    for p_ in range(q.shape[1]):
        dq = np.zeros_like(q)
        dq[:, p_] = eps
        d = (fn(q + dq) - fn(q - dq)) / (2 * eps)  # every frame moved: each row sees only its own
        out[:, :, p_] = d
    return out


def test_rotation_partials_are_the_rotations_and_their_derivatives():
    q = np.random.default_rng(3).normal(0, 0.5, (4, 6))
    R, dR = rotation_partials(q)
    assert np.allclose(R, rotations(q), atol=1e-15)
    for p_ in range(3):
        dq = np.zeros_like(q)
        dq[:, 3 + p_] = 1e-6
        assert np.allclose(dR[p_], (rotations(q + dq) - rotations(q - dq)) / 2e-6, atol=1e-8)


def test_pair_and_prior_jacobians_match_central_differences():
    for seed in (1, 2, 3):
        rng = np.random.default_rng(seed)
        pb, q = _problem(rng)
        z = rng.normal(0, 2, len(pb.CI))
        R, dR = rotation_partials(q)
        Ji, Jj = bundle._pair_jacobian(pb, q, z, pb.pair_res(q, q, z), R, dR)
        ni = _numeric(lambda qa: pb.pair_res(qa, q, z), q, pb.CI)
        nj = _numeric(lambda qa: pb.pair_res(q, qa, z), q, pb.CJ)
        scale = np.abs(ni).max()
        assert np.abs(Ji - ni).max() < 1e-6 * scale
        assert np.abs(Jj - nj).max() < 1e-6 * scale
        zp = rng.normal(0, 2, len(pb.PR_C))
        for prob in (pb, pb.centred_priors()):
            Jp = bundle._prior_jacobian(prob, q, zp, R, dR)
            npr = _numeric(lambda qa: prob.prior_res(qa, zp), q, pb.PR_C)
            assert np.abs(Jp - npr).max() < 1e-6 * np.abs(npr).max()


def test_a_wrong_jacobian_is_caught():
    """The comparison above fails when a derivative is wrong (the heights' pixel-scale term dropped)."""
    rng = np.random.default_rng(1)
    pb, q = _problem(rng)
    z = np.zeros(len(pb.CI))
    R, dR = rotation_partials(q)
    Ji, _ = bundle._pair_jacobian(pb, q, z, np.zeros((len(pb.CI), 2)), R, dR)
    ni = _numeric(lambda qa: pb.pair_res(qa, q, z), q, pb.CI)
    assert np.abs(Ji - ni).max() > 1e-3 * np.abs(ni).max()


def test_symmetric_sparse_solve_matches_dense():
    rng = np.random.default_rng(0)
    A = sparse.random(400, 120, density=0.05, random_state=1) + sparse.eye(400, 120)
    N = (A.T @ A).tocsc() + sparse.diags(np.full(120, 1e-6))
    b = rng.normal(size=(120, 3))
    x = sparse_solve(N, b)
    assert np.allclose(x, np.linalg.solve(N.toarray(), b), rtol=1e-9, atol=1e-12)
    assert np.allclose(sparse_solve(N, b[:, 0]), x[:, 0])


def test_normal_equations_summed_by_chunks_are_the_whole_jacobians(monkeypatch):
    """The normal equations built MATCH_CHUNK matches at a time equal J^T J and -J^T r of the whole
    weighted Jacobian (each match's rows once: a skipped or repeated chunk would show)."""
    rng = np.random.default_rng(4)
    pb, q = _problem(rng, m=61)
    z = np.zeros(len(pb.CI))
    zp = np.zeros(len(pb.PR_C))
    R, dR = rotation_partials(q)
    n_par = q.size
    blocks, rhs = bundle._prior_rows(pb, q, None, np.zeros(0), zp, None, None, R, dR, n_par)
    pair_blocks, pair_rhs = bundle._match_rows(pb, q, None, z, None, None, None, None, R, dR, n_par)
    J = sparse.vstack(blocks + pair_blocks).toarray()
    r = np.concatenate(rhs + pair_rhs)
    assert J.shape[0] == 2 * 61 + 2 * len(pb.PR_C) + 2 * len(q)
    for chunk in (7, 61, 1000):
        monkeypatch.setattr(bundle, "MATCH_CHUNK", chunk)
        N, g = bundle._normal_equations(pb, q, None, np.zeros(0), z, zp, None, None)
        assert np.allclose(N.toarray(), J.T @ J, rtol=1e-12, atol=1e-12 * np.abs(J.T @ J).max())
        assert np.allclose(g, -(J.T @ r), rtol=1e-12, atol=1e-12 * np.abs(J.T @ r).max())


def test_a_larger_lens_model_that_moves_the_centre_is_not_kept():
    """k3, p1, p2 are kept when they cut the robust cost by 5 % and leave the principal point within
    its prior (2 % of the width) of the base solve; tangential terms of 1-2 % with the centre 76 px
    away (a 16-photo flight at 200 m, placed 12 % small) are a trade of the two, not a lens."""
    base = replace(Camera.from_hfov(960, 540, 72.0), cx=482.4, cy=271.6, k1=-0.167, k2=0.023)
    near = replace(base, cx=480.0, cy=270.1, k3=0.01, p1=-6e-4, p2=1e-4)
    traded = replace(base, cx=406.3, cy=330.0, p1=-0.0115, p2=0.0165)
    assert intrinsics.keeps_extension(base, near, 4106.0, 3888.0, 0.02)
    assert not intrinsics.keeps_extension(base, traded, 4106.0, 3888.0, 0.02)
    assert not intrinsics.keeps_extension(base, near, 4106.0, 3950.0, 0.02)  # under 5 % less: noise fitted
