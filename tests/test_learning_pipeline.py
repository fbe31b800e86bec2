"""End-to-end test of perception + learning on a synthetic wall switch (no simulator).

A tiny numpy ray caster renders a wall with a plate and a lever from slightly different robot
poses; a skill "succeeds" in a band just below the lever (as the toggle does in the simulator).
Active learning over a few views must find that band well enough that the KDE choice on fresh
views acts inside it.
"""
import numpy as np

from learning import BalancedSVM, PCABasis, choose_point, select
from perception import Frame, PatchFeatures, RegisteredCloud, sample_candidates

W, H, WALL_X = 320, 240, 0.7
LEVER = np.array([WALL_X, 0.0, 1.0])


def _success(points):
    """Ground truth of the synthetic skill: a 2.6 × 2 cm band 1–3 cm below the lever centre."""
    dy, dz = points[:, 1] - LEVER[1], points[:, 2] - LEVER[2]
    return (np.abs(dy) < 0.013) & (dz > -0.03) & (dz < -0.01) & (np.abs(points[:, 0] - WALL_X)
                                                                  < 0.01)


def _render(rng):
    """An RGB-D frame of the wall from a robot pose with a few cm / degrees of error."""
    yaw, pitch = rng.normal(0, np.radians(2.5), 2)
    cam = np.array([0.0, 0.0, 1.0]) + rng.normal(0, 0.02, 3)
    cy_, sy_, cp, sp = np.cos(yaw), np.sin(yaw), np.cos(pitch), np.sin(pitch)
    forward = np.array([cy_ * cp, sy_ * cp, -sp])
    right = np.array([sy_, -cy_, 0.0])                   # camera x (image right)
    down = np.cross(forward, right)                      # camera y (image down)
    R = np.stack([right, down, forward], axis=1)         # base <- camera rotation
    f = (W / 2) / np.tan(np.radians(22.5))
    K = np.array([[f, 0, W / 2], [0, f, H / 2], [0, 0, 1]])
    v, u = np.mgrid[0:H, 0:W]
    rays = np.stack([(u - W / 2) / f, (v - H / 2) / f, np.ones_like(u, float)], axis=-1) @ R.T
    t = (WALL_X - cam[0]) / rays[..., 0]                 # ray parameter = depth along the axis
    hit = cam + t[..., None] * rays
    y, z = hit[..., 1], hit[..., 2]
    grey = 140 + 12 * np.sin(y * 90) * np.cos(z * 70)    # wall texture
    plate = (np.abs(y) < 0.04) & (np.abs(z - 1.0) < 0.06)
    lever = (np.abs(y) < 0.008) & (np.abs(z - 1.0) < 0.012)
    grey = np.where(plate, 235, grey)
    grey = np.where(lever, 70, grey) * rng.uniform(0.9, 1.1)      # lighting drift
    rgb = np.clip(np.stack([grey, grey * 0.97, grey * 0.9], axis=-1), 0, 255).astype(np.uint8)
    depth = (t + rng.normal(0, 0.001, t.shape)).astype(np.float32)
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, cam
    return Frame(rgb=rgb, depth=depth, K=K, T_base_cam=T)


def _candidates(rng, features, count=500):
    frame = _render(rng)
    cloud = RegisteredCloud.from_frame(frame)
    hint = LEVER + np.array([0.0, 0.02, 0.02])           # the user's pointer, a bit off
    idx = sample_candidates(cloud, hint, (0.04, 0.04, 0.04), count, rng)
    return cloud.points[idx], features.compute(frame.rgb, cloud.pixels[idx])


def test_active_learning_finds_the_success_band_and_kde_acts_inside_it():
    """After practice, the decision-weighted KDE choice on fresh views lands in the success band."""
    rng = np.random.default_rng(0)
    features = PatchFeatures()
    points, X = _candidates(rng, features)
    basis = PCABasis(50).fit(X)
    labelled_X, labels = [], []
    # tour: label (random) candidates until there is a success and a failure
    order = rng.permutation(len(points))
    for i in order:
        labelled_X.append(basis.transform(X[i:i + 1])[0])
        labels.append(bool(_success(points[i:i + 1])[0]))
        if len(set(labels)) == 2:
            break
    in_a_row = 0                                         # views converged on arrival
    for view in range(20):                               # practice visits
        if view:
            points, X = _candidates(rng, features)
        Z = basis.transform(X)
        untried = np.ones(len(points), bool)
        for step in range(6):                            # at most 6 labels per visit
            svm = BalancedSVM(C=1.0, gamma="scale").fit(np.array(labelled_X), np.array(labels))
            pool = np.flatnonzero(untried)
            pick = select("active", svm, Z[pool], rng)
            if pick.converged:
                break
            i = pool[pick.index]
            untried[i] = False
            labelled_X.append(Z[i])
            labels.append(bool(_success(points[i:i + 1])[0]))
        in_a_row = in_a_row + 1 if step == 0 and pick.converged else 0
        if in_a_row == 3:
            break
    svm = BalancedSVM(C=1.0, gamma="scale").fit(np.array(labelled_X), np.array(labels))
    first_try, first_try_plain, recalls, false_positive_rates = 0, 0, [], []
    for _ in range(8):                                   # execution on fresh views
        points, X = _candidates(rng, features)
        decision = svm.decision_function(basis.transform(X))
        i, _ = choose_point(points, decision, weights="decision")
        first_try += bool(_success(points[i:i + 1])[0])
        plain, _ = choose_point(points, decision)
        first_try_plain += bool(_success(points[plain:plain + 1])[0])
        truth = _success(points)
        recalls.append(((decision > 0) & truth).sum() / max(truth.sum(), 1))
        false_positive_rates.append(((decision > 0) & ~truth).sum() / max((~truth).sum(), 1))
    print(f"\n{len(labels)} labels ({sum(labels)} successes), converged: {in_a_row == 3}, "
          f"first-try successes {first_try}/8 (unweighted KDE {first_try_plain}/8), "
          f"recall {np.round(recalls, 2).tolist()}, "
          f"false positive rate {np.round(false_positive_rates, 3).tolist()}")
    assert first_try >= 7
    assert np.mean(recalls) > 0.5 and np.mean(false_positive_rates) < 0.1
