"""Tests of learning.models: classifiers fitted from the store's examples."""
import numpy as np

from learning import BalancedSVM, DeviceStore, Example, PCABasis
from learning.models import SkillModels


def _examples(n, dim=20, seed=0):
    rng = np.random.default_rng(seed)
    X = rng.normal(size=(n, dim)).astype(np.float32)
    y = X[:, 0] > 0.8
    return [Example(X[i], bool(y[i]), rng.normal(size=3), frame_id=f"f{i // 5}", pose_id=i % 8,
                    origin="practice" if i % 3 else "tour", stamp=float(i)) for i in range(n)]


def test_models_refit_from_examples_with_the_stored_basis(tmp_path):
    """get() is None until both classes exist, projects with the basis, and refits only on change."""
    examples = _examples(40)
    X = np.stack([e.features for e in examples])
    y = np.array([e.label for e in examples], dtype=int)
    basis = PCABasis(5).fit(X)
    with DeviceStore.open(tmp_path / "s.db") as store:
        models = SkillModels(store)
        models = SkillModels(store)
        store.set_skill("sw", "up", basis=basis, hyperparams={"C": 2.0, "gamma": 0.1},
                        features={"sizes": [41, 81], "out": 31})
        negatives = [e for e in examples if not e.label]
        store.append("sw", "up", negatives[0])
        assert models.get("sw", "up") is None
        for e in examples:
            if e is not negatives[0]:
                store.append("sw", "up", e)
        model = models.get("sw", "up")
        assert model is models.get("sw", "up")                       # cached
        order = [negatives[0]] + [e for e in examples if e is not negatives[0]]
        Xo = np.stack([e.features for e in order])
        yo = np.array([e.label for e in order], dtype=int)
        ref = BalancedSVM(C=2.0, gamma=0.1).fit(basis.transform(Xo), yo)
        Z = basis.transform(X)
        assert np.allclose(model.decision_function(Z), ref.decision_function(Z))
        assert store.counts("sw", "up") == (int((y == 0).sum()), int(y.sum()))
        store.append("sw", "up", examples[0])
        assert models.get("sw", "up") is not model                   # new example, new fit
        refit = models.get("sw", "up")
        store.set_skill("sw", "up", hyperparams={"C": 5.0, "gamma": 0.1})
        assert models.get("sw", "up").C == 5.0 and models.get("sw", "up") is not refit
        record = store.skill_record("sw", "up")
        assert record.features == {"sizes": [41, 81], "out": 31}
        assert np.allclose(record.basis.transform(X), Z, atol=1e-6)
        assert store.skill_record("sw", "down") is None
