"""Tests of executive.settings: --set overrides and the classifiers the settings describe."""
import numpy as np
import pytest

from executive.settings import Settings, parse_overrides
from homeskills.errors import ConfigError
from learning import DeviceStore, Example


def test_overrides_are_typed_like_the_defaults():
    """bool, float, int and str settings come back as their default's type."""
    out = parse_overrides(["localize=false", "geometry_length=0.005", "min_per_class=3",
                           "stop_rule=support_margin", "tour_on_device=YES",
                           "supersede_factor=1"])
    assert out == {"localize": False, "geometry_length": 0.005, "min_per_class": 3,
                   "stop_rule": "support_margin", "tour_on_device": True,
                   "supersede_factor": 1.0}
    assert type(out["min_per_class"]) is int and type(out["supersede_factor"]) is float
    assert type(out["localize"]) is bool
    for text, value in (("true", True), ("1", True), ("no", False), ("0", False)):
        assert parse_overrides([f"localize={text}"]) == {"localize": value}
    assert Settings(**out).min_per_class == 3


def test_no_overrides_give_an_empty_dict():
    """No items, no overrides; a later item for the same name wins."""
    assert parse_overrides([]) == {}
    assert parse_overrides(["min_per_class=2", "min_per_class=7"]) == {"min_per_class": 7}


def test_an_unknown_setting_is_a_config_error_with_a_suggestion():
    """A misspelt name raises ConfigError naming the item and suggesting the right name."""
    with pytest.raises(ConfigError, match=r"--set geometry_lenght=0\.005: no setting named "
                                          r"'geometry_lenght' — did you mean 'geometry_length'\?"):
        parse_overrides(["geometry_lenght=0.005"])
    with pytest.raises(ConfigError, match="--set localize: expected NAME=VALUE"):
        parse_overrides(["localize"])                 # no '='


def _refused(item: str) -> str:
    """The ConfigError's message for one --set item (the test fails if none is raised)."""
    with pytest.raises(ConfigError) as e:
        parse_overrides([item])
    return str(e.value)


def test_a_value_of_the_wrong_type_is_a_config_error_naming_the_setting():
    """An int, float or bool setting given text it cannot take names the setting and type."""
    cases = (("min_per_class=many", "min_per_class takes an integer, got 'many'"),
             ("min_per_class=2.5", "min_per_class takes an integer, got '2.5'"),
             ("geometry_length=short", "geometry_length takes a number, got 'short'"),
             ("localize=maybe", "localize takes true or false, got 'maybe'"))
    for item, message in cases:
        assert f"--set {item}: {message}" in _refused(item), item


def test_a_value_out_of_its_range_is_a_config_error_and_a_settings_error():
    """A negative length, a count below its least, a fraction outside its interval: --set
    names the item and what the setting must be; Settings(...) itself refuses the value."""
    cases = (("working_radius=-1", "working_radius must not be negative"),
             ("follow_working=-3", "follow_working must not be negative"),
             ("geometry_length=0", "geometry_length must be greater than 0"),
             ("min_per_class=0", "min_per_class must be at least 1"),
             ("candidates_runtime=1", "candidates_runtime must be at least 2"),
             ("supersede_factor=1.5", "supersede_factor must lie between 0 and 1"),
             ("drift_radius=nan", "drift_radius must be a number"))
    for item, message in cases:
        assert _refused(item) == f"--set {item}: {message}", item
    # the off switches and the settings that take any number still pass
    assert parse_overrides(["working_radius=0", "follow_working=0", "deepest_margin=-0.2",
                            "retry_rate_tolerance=-1"]) == {
        "working_radius": 0.0, "follow_working": 0, "deepest_margin": -0.2,
        "retry_rate_tolerance": -1.0}
    with pytest.raises(ValueError, match="The 'working_radius' parameter of Settings must not "
                                         "be negative"):
        Settings(working_radius=-0.01)


def test_a_tuple_setting_takes_a_path_not_its_characters():
    """--set prior_stores=a.db gives one store path, not ('a', '.', 'd', 'b')."""
    assert parse_overrides(["prior_stores=a.db"]) == {"prior_stores": ("a.db",)}


def test_models_honour_classifier_features(tmp_path):
    """Settings.models(store) uses the settings' feature space, length and superseding."""
    with DeviceStore.open(tmp_path / "s.db") as store:
        for mode in ("geometry", "appearance", "both"):
            models = Settings(classifier_features=mode, geometry_length=0.004,
                              supersede_radius=0.02, training_window=50).models(store)
            assert models.space.mode == mode and models.space.length == 0.004
            assert models.supersede_radius == 0.02 and models.window == 50
            # only the geometry space can borrow other devices' examples
            assert (models.priors is not None) == (mode == "geometry")
        with pytest.raises(ValueError, match="'mode' parameter of FeatureSpace"):
            Settings(classifier_features="colour").models(store)


def test_geometry_models_learn_from_where_the_tries_were(tmp_path):
    """With geometry features the classifier separates tries by their place relative to the
    reference, whatever their (identical) appearance."""
    rng = np.random.default_rng(0)
    with DeviceStore.open(tmp_path / "s.db") as store:
        for _ in range(10):
            reference = np.array([0.6, 0.0, 1.2]) + rng.normal(0, 0.03, 3)
            for label, z in ((1, 0.0), (0, 0.03)):
                offset = np.array([0.0, 0.0, z]) + rng.normal(0, 0.001, 3)
                store.append("sw", "up", Example(np.zeros(4), label, reference + offset,
                                                 reference=reference))
        settings = Settings(classifier_features="geometry", prior="none")
        models = settings.models(store)
        model = models.get("sw", "up")
        probe = models.features("sw", "up", np.zeros((2, 4)),
                                np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.03]]))
        assert probe == pytest.approx(np.array([[0, 0, 0], [0, 0, 0.03]]) /
                                      (np.sqrt(2) * settings.geometry_length))
        d = model.decision_function(probe)
        assert d[0] > 0 > d[1]


def test_a_text_setting_outside_its_choices_is_a_config_error():
    """A misspelt strategy or stop rule is refused before anything is opened, with a suggestion."""
    with pytest.raises(ConfigError, match="tour_strategy must be one of .*did you mean 'explore'"):
        parse_overrides(["tour_strategy=explor"])
    with pytest.raises(ConfigError, match="stop_rule must be one of support_margin, stable"):
        parse_overrides(["stop_rule=never"])
    assert parse_overrides(["execution_choice=kde"]) == {"execution_choice": "kde"}


def test_execution_point_measures_depth_as_deepest_depth_from_says():
    """A region confident (decision above ``deepest_margin``) only in a patch on its rim: with
    ``deepest_depth_from="margin"`` execution takes the patch's centre, with ``"boundary"``
    (the default) the patch's point deepest inside the whole region."""
    from executive.nodes.select import execution_point
    ys, zs = np.meshgrid(np.arange(-0.05, 0.0501, 0.002), np.arange(-0.05, 0.0501, 0.002))
    points = np.c_[np.full(ys.size, 0.6), ys.ravel(), zs.ravel()]
    radius = np.hypot(points[:, 1], points[:, 2])
    patch = np.hypot(points[:, 1] - 0.024, points[:, 2]) <= 0.01
    decision = np.where(radius <= 0.03, np.where(patch, 0.9, 0.3), -1.0)
    rim, _ = execution_point(Settings(deepest_depth_from="margin"), points, decision)
    deep, _ = execution_point(Settings(), points, decision)
    assert patch[rim] and patch[deep]
    assert radius[rim] > 0.02 and radius[deep] < 0.018
    assert execution_point(Settings(), points, decision,
                           preferred=np.zeros(len(points), bool))[0] == deep
    assert parse_overrides(["deepest_depth_from=margin"]) == {"deepest_depth_from": "margin"}
    with pytest.raises(ConfigError, match="deepest_depth_from must be one of margin, boundary"):
        parse_overrides(["deepest_depth_from=rim"])


def test_execution_point_follows_the_rate_and_boundary_settings():
    """``rate_tolerance`` 1 (the default) ignores the examples' success rate (the plain deepest
    point); 0.2 keeps to the part of the region where they succeeded; ``deepest_without_boundary``
    picks the mode or (the default) the largest decision when every candidate is predicted to
    succeed. ``retry_choice="agreed"`` does both for a retry only."""
    from executive.nodes.select import execution_point
    ys, zs = np.meshgrid(np.arange(-0.04, 0.0401, 0.002), np.arange(-0.04, 0.0401, 0.002))
    points = np.c_[np.full(ys.size, 0.6), ys.ravel(), zs.ravel()]
    big = np.hypot(points[:, 1] - 0.015, points[:, 2]) <= 0.022
    small = np.hypot(points[:, 1] + 0.022, points[:, 2]) <= 0.012
    decision = np.where(big | small, 1.0, -1.0)
    rate = np.where(small, 0.9, np.where(big, 0.5, 0.2))
    plain, _ = execution_point(Settings(), points, decision, rate)
    ours, _ = execution_point(Settings(rate_tolerance=0.2), points, decision, rate)
    assert big[plain] and not small[plain]
    assert small[ours]
    everywhere = 0.6 + np.abs(points[:, 1])               # largest at the view's rim
    agreed = Settings(retry_choice="agreed", retry_rate_tolerance=0.2)
    assert execution_point(agreed, points, decision, rate)[0] == plain        # a first try
    assert small[execution_point(agreed, points, decision, rate, retry=True)[0]]
    assert execution_point(Settings(retry_choice="first"), points, decision, rate,
                           retry=True)[0] == plain
    mode, _ = execution_point(Settings(deepest_without_boundary="mode"), points, everywhere)
    rim, _ = execution_point(Settings(), points, everywhere)
    assert abs(points[mode, 1]) < 0.02 and rim == int(np.argmax(everywhere))
    assert execution_point(agreed, points, everywhere, retry=True)[0] == mode
    assert parse_overrides(["deepest_without_boundary=largest"]) == \
        {"deepest_without_boundary": "largest"}
    with pytest.raises(ConfigError, match="must be one of mode, largest"):
        parse_overrides(["deepest_without_boundary=rim"])
    assert parse_overrides(["retry_choice=agreed"]) == {"retry_choice": "agreed"}
    with pytest.raises(ConfigError, match="retry_choice must be one of first, agreed"):
        parse_overrides(["retry_choice=best"])


def test_working_near_waits_for_a_runtime_failure_and_follows_follow_working():
    """``working_near`` says nothing while the skill's newest runtime labels are all successes
    (a world that did not change) or with ``follow_working=0``; after a failure it marks the
    candidates near the successes no later failure contradicted."""
    from executive.nodes.select import working_near

    class Models:
        def __init__(self, places, labels):
            self.places, self.labels = np.asarray(places, float), np.asarray(labels)
            self.asked = []

        def runtime_places(self, device, skill, newest):
            self.asked.append(newest)
            return self.places[-newest:], self.labels[-newest:]

    candidates = np.array([[0, 0, 0.02], [0, 0, -0.02], [0, 0.03, 0.0]])
    calm = Models([[0, 0, 0.02], [0, 0, -0.02]], [1, 1])
    assert working_near(Settings(), calm, "d", "s", candidates) is None
    changed = Models([[0, 0, -0.021], [0, 0, -0.02], [0, 0, 0.019]], [1, 0, 1])
    assert working_near(Settings(), changed, "d", "s", candidates).tolist() == \
        [True, False, False]
    assert changed.asked == [Settings().follow_working]
    assert working_near(Settings(follow_working=0), changed, "d", "s", candidates) is None
    assert working_near(Settings(), changed, "d", "s", None) is None
    # only the newest `follow_working` labels are read: the failure two labels back drops out
    assert working_near(Settings(follow_working=1), changed, "d", "s", candidates) is None
