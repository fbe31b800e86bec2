"""Seeing a device for a skill: capture, locate the device, sample candidates, compute features.

One routine, :func:`look`, used by the :class:`~executive.nodes.perceive.Perceive` node and by
the evaluation alike (a generator: the head and the arm move first, one ``yield`` per tick).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Generator

import numpy as np

from executive.context import Capture
from learning.errors import StoreError
from perception.errors import PerceptionError

__all__ = ["LookRequest", "look", "map_to_base", "stored_basis", "LANDMARK"]

LANDMARK = "landmark"           # the store's array group of a skill's landmark
SIGHTINGS = "sightings"         # ... of where its captures saw the located reference (map frame)


def map_to_base(point_map: np.ndarray, pose) -> np.ndarray:
    """A map-frame point in the base frame of a robot believed to stand at ``pose``."""
    T = np.linalg.inv(pose.matrix())
    return (T @ np.append(np.asarray(point_map, float)[:3], 1.0))[:3]


def stored_basis(store, device: str, skill: str):
    """The PCA basis stored for (device, skill), or None."""
    record = store.skill_record(device, skill)
    return None if record is None else record.basis


@dataclass(frozen=True)
class LookRequest:
    """What to look at: the skill, how many candidates, around what, with which prior.

    ``centre`` (base frame) replaces the device's reference as the centre of the search prior
    (the point a complement handed over); ``sigma`` replaces the skill's search σ (a number for
    a spherical prior; ``sigma_scale`` scales the skill's σ); ``fit_basis`` fits and stores the
    PCA basis on this capture (the tour); ``on_device`` samples only on and next to the device
    found in this capture around the located reference — or, when that region lies outside the
    device's safe zone, around ``device_near`` (base frame; the point the other skill handed
    over); ``in_zone`` draws candidates only inside the device's safe zone.
    """

    device: str
    skill: str
    count: int
    centre: np.ndarray | None = None
    sigma: Any = None
    fit_basis: bool = False
    pose_id: int | None = None
    on_device: bool = False
    sigma_scale: float = 1.0
    device_near: np.ndarray | None = None
    in_zone: bool = False


def look(handles: dict[str, Any], request: LookRequest) -> Generator[None, None, Capture]:
    """Stow the tool, look at the device, capture, locate it, sample and featurise candidates.

    ``handles`` are a tree's handles (robot, store, models, registry, rng, settings). The
    device's reference is its stored hint seen from the believed pose; with the settings'
    ``localize`` the skill's landmark (cut from its first capture) is found in this capture and
    the reference moves to where the device really is.
    """
    robot, store, settings = handles["robot"], handles["store"], handles["settings"]
    device, skill = request.device, request.skill
    believed = map_to_base(store.device(device).hint, robot.estimated_pose())
    gaze = believed if request.centre is None else np.asarray(request.centre, float)
    yield from robot.move_tool_home()
    yield from robot.look_at(gaze)
    from perception.candidates import sample_candidates
    from perception.cloud import RegisteredCloud
    frame = robot.capture()
    cloud = RegisteredCloud.from_frame(frame)
    nearest = float(np.linalg.norm(cloud.points[cloud.nearest(believed)] - believed))
    if nearest > 2 * settings.max_reference_offset:     # no landmark search can help
        raise PerceptionError(f"device '{device}' is out of view: the nearest point of the "
                              f"cloud is {nearest:.2f} m from its reference")
    landmark: dict = {}             # a first capture's landmark, stored once the capture is good
    located, score, shift = _locate(store, settings, device, skill, frame, cloud, believed,
                                    handles["rng"], landmark)
    sighting: dict = {}             # this capture's sighting, stored once the capture is good
    error = _stop_error(handles, device, skill, located, score, sighting)
    zone_offset = _zone_offset(settings, error)
    region = None
    if request.on_device:
        from perception.device_region import find_device
        seed = int(handles["rng"].integers(2 ** 31))
        region = find_device(frame, cloud, located, seed=seed)
        if request.device_near is not None and _not_the_device(
                handles, device, region, request.device_near, zone_offset):
            # an open drawer's landmark is the cabinet above it: the front is where the other
            # skill left it
            around = find_device(frame, cloud, np.asarray(request.device_near, float),
                                 seed=seed)
            region = around if around.found or region.found else region
    if request.centre is not None:
        centre = _handed_over(handles, device, skill, np.asarray(request.centre, float), located)
    elif region is not None and region.found:
        centre = region.centre
    else:
        centre = located + _success_offset(handles, device, skill)
    full = np.asarray(handles["registry"].get(skill).search_sigma, float)
    sigma = request.sigma if request.sigma else full * request.sigma_scale
    tries = [(centre, sigma), (located, sigma), (believed, sigma)]
    if not request.sigma and request.sigma_scale < 1:
        # the narrowed prior may miss a front a few centimetres deeper than usual: the full
        # prior around the same centre comes before the located reference (a cabinet's rail)
        tries.insert(1, (centre, full))
    centre, sigma = _in_view(cloud, tries, settings.max_reference_offset, device)
    allowed = region.near if region is not None and region.found else None
    in_zone = _in_zone(handles, device, cloud.points, zone_offset) if request.in_zone else None
    if in_zone is not None:
        allowed = in_zone if allowed is None else allowed & in_zone
        if region is not None and region.found and not allowed.any():
            allowed = in_zone           # the region found lies outside the zone: not the device
    indices = sample_candidates(cloud, centre, sigma, request.count, handles["rng"],
                                allowed=allowed)
    if len(indices) < 2:
        where = " inside its safe zone" if in_zone is not None else ""
        raise PerceptionError(f"only {len(indices)} candidate point(s) near the reference "
                              f"of '{device}'{where}")
    if landmark:        # not before: a capture that missed the device must not become its view
        store.set_skill_arrays(device, skill, LANDMARK, landmark)
    if sighting:        # nor count among where its captures saw it
        store.set_skill_arrays(device, skill, SIGHTINGS, sighting, refit=False)
    raw = np.asarray(_extractor(store, settings, device, skill, frame)
                     .compute(frame.rgb, cloud.pixels[indices]))
    basis = _basis(handles, request, raw, frame)
    geometry = cloud.points[indices] - located
    space = handles["models"].space
    features = space.transform(raw, geometry, basis)
    return Capture(frame, cloud, centre, np.asarray(indices), raw, features, request.pose_id,
                   located=located, located_score=score, shift=shift, zone_offset=zone_offset,
                   stop_error=(None if error is None or error[1] < MIN_SIGHTINGS
                               else error[0]))


def device_zone(handles, device: str, zone_offset: np.ndarray | None = None):
    """The device's safe zone (map frame) from the home, moved by ``zone_offset`` (None: the
    device has no zone, or there is no home)."""
    home = handles.get("home")
    spec = home.devices.get(device) if home is not None else None
    zone = getattr(spec, "safe_zone", None)
    if zone is None or zone_offset is None:
        return zone
    return zone.moved(zone_offset)


def _in_zone(handles, device: str, points: np.ndarray,
             zone_offset: np.ndarray | None) -> np.ndarray | None:
    """Which of ``points`` (base frame) lie inside the device's safe zone, placed by the pose
    belief (None: the device has no zone, or there is no home)."""
    zone = device_zone(handles, device, zone_offset)
    if zone is None:
        return None
    return zone.in_base(handles["robot"].estimated_pose()).inside(points)


def _outside_zone(handles, device: str, point: np.ndarray,
                  zone_offset: np.ndarray | None) -> bool:
    inside = _in_zone(handles, device, np.asarray(point, float), zone_offset)
    return inside is not None and not bool(inside)


def _not_the_device(handles, device: str, region, handed: np.ndarray,
                    zone_offset: np.ndarray | None) -> bool:
    """Whether the region found around the located reference is not the device the other
    skill just left at ``handed`` (base frame): it lies outside the safe zone — or, with the
    settings' ``handoff_reach`` > 0, none was found or none of its points lies within that
    reach of ``handed``."""
    if region.found and _outside_zone(handles, device, region.centre, zone_offset):
        return True
    reach = handles["settings"].handoff_reach
    if reach <= 0:
        return False
    if not region.found or len(region.points) == 0:
        return True
    gaps = np.linalg.norm(region.points - np.asarray(handed, float).reshape(3), axis=1)
    return float(gaps.min()) > reach


MIN_SIGHTINGS = 5
"""Captures of a skill whose located references are averaged before one stop's error is
judged by them (``repark_shift``)."""


def _stop_error(handles, device: str, skill: str, located: np.ndarray,
                score: float | None, sighting: dict) -> tuple[np.ndarray, int] | None:
    """How far (map frame) this capture's located reference, placed in the map by the pose
    belief, lies from where every capture of the skill placed it on average — the base's
    localization error at the device (the errors of many drives average out) — and how many
    captures that average holds, this one included. The store's running sum with this
    sighting added is put in ``sighting`` for the caller to store once the capture turned out
    to show the device. None when the landmark was not found, or when neither
    ``zone_follows_device`` nor ``repark_shift`` asks for it."""
    settings, store = handles["settings"], handles["store"]
    if score is None or not (settings.zone_follows_device or settings.repark_shift > 0):
        return None
    pose = handles["robot"].estimated_pose()
    seen = (pose.matrix() @ np.append(np.asarray(located, float), 1.0))[:3]
    before = store.skill_arrays(device, skill, SIGHTINGS)
    total = np.asarray(before.get("sum", np.zeros(3)), float) + seen
    count = int(np.asarray(before.get("count", 0))) + 1
    sighting.update({"sum": total, "count": np.asarray(count)})
    return seen - total / count, count


def _zone_offset(settings, error: tuple[np.ndarray, int] | None) -> np.ndarray | None:
    """With ``zone_follows_device``: how far (map frame) the safe zone moves for this capture —
    the stop's error (:func:`_stop_error`). None when the setting is off or the landmark was
    not found; zero when the error exceeds ``max_reference_offset`` (a match that far off is
    not trusted to move the zone)."""
    if not settings.zone_follows_device or error is None:
        return None
    offset = error[0]
    if float(np.linalg.norm(offset)) > settings.max_reference_offset:
        return np.zeros(3)
    return offset


def _in_view(cloud, tries: list[tuple[np.ndarray, Any]], limit: float, device: str
             ) -> tuple[np.ndarray, Any]:
    """The first (centre, σ) of ``tries`` with cloud points within 3 σ of the centre (the
    device may not be where the learned prior expects it: a drawer that is not open after
    all)."""
    from perception.candidates import prior_log_weights
    nearest = np.inf
    for centre, sigma in tries:
        spread = np.broadcast_to(np.asarray(sigma, float), (3,))
        nearest = min(nearest, float(np.linalg.norm(cloud.points[cloud.nearest(centre)]
                                                    - centre)))
        if nearest <= limit and prior_log_weights(cloud.points, centre, spread).max() >= -4.5:
            return centre, sigma
    raise PerceptionError(f"device '{device}' is out of view: the nearest point of the cloud "
                          f"is {nearest:.2f} m from its reference")


def _locate(store, settings, device: str, skill: str, frame, cloud, believed: np.ndarray,
            rng, new_landmark: dict) -> tuple[np.ndarray, float | None, np.ndarray]:
    """The device's reference in this capture — the centre of the device's region in the
    capture its landmark was cut from — found from the skill's landmark, or from the belief;
    its correlation score (None: not found); and how far from where the pose belief put it the
    device was found. A skill without a landmark gets one cut from this capture (its first),
    around the device's region nearest the hint, put in ``new_landmark`` for the caller to
    store once the capture turned out to show the device."""
    if not settings.localize:
        return believed, None, np.zeros(3)
    from perception.landmark import Landmark, locate
    arrays = store.skill_arrays(device, skill, LANDMARK)
    if not arrays:
        from perception.device_region import find_device
        region = find_device(frame, cloud, believed, seed=int(rng.integers(2 ** 31)))
        offset = region.centre - believed if region.found else np.zeros(3)
        # cut around the device itself, not around the hint: an open drawer's hint shows the
        # inside of its box, which looks the same everywhere
        try:
            landmark = Landmark.from_frame(frame, believed + offset)
        except PerceptionError:
            landmark, offset = Landmark.from_frame(frame, believed), np.zeros(3)
        new_landmark.update({**landmark.to_arrays(), "offset": offset, "anchor": np.zeros(3)})
        return believed + offset, 1.0, np.zeros(3)
    # offset: from the hint to the landmark's reference; anchor: from there to the device's
    # region centre (landmarks of older stores were cut at the hint: offset 0)
    offset = np.asarray(arrays.get("offset", np.zeros(3)), float)
    anchor = np.asarray(arrays.get("anchor", np.zeros(3)), float)
    found = locate(frame, Landmark.from_arrays(arrays), believed + offset,
                   search_m=settings.localize_search, refine_m=settings.localize_refine)
    if not found.found:
        return believed + offset + anchor, None, np.zeros(3)
    return found.point + anchor, found.score, found.shift


def _handed_over(handles, device: str, skill: str, handed: np.ndarray,
                 located: np.ndarray) -> np.ndarray:
    """Where to centre a capture that the other skill of the pair handed ``handed`` to: there,
    unless the skill has succeeded before and, across the device's face (the base frame's
    lateral and vertical axes), the point lies more than the settings' ``handoff_sigmas`` of
    its search prior from where its successes lie (the located reference plus their average
    offset) — a drawer pushed shut 8 cm above its handle hands that point to drawer.open,
    whose prior around it holds no point of the handle. Then the centre moves across the face
    to where they lie, at the handed-over depth (an open drawer's front is where the pull
    left it, not where the landmark puts it)."""
    limit = handles["settings"].handoff_sigmas
    if limit <= 0 or handles["store"].counts(device, skill)[1] == 0:
        return handed
    usual = located + handles["models"].success_offset(device, skill)
    sigma = np.asarray(handles["registry"].get(skill).search_sigma, float)
    if float(np.linalg.norm(((handed - usual) / sigma)[1:])) <= limit:
        return handed
    return np.array([handed[0], usual[1], usual[2]])


def _success_offset(handles, device: str, skill: str) -> np.ndarray:
    """Where the skill's successes lie, on average, relative to the located reference, as the
    classifier weighs them (zero before the first success, or unless the settings centre the
    prior on them)."""
    if not handles["settings"].centre_on_successes:
        return np.zeros(3)
    return handles["models"].success_offset(device, skill)


def _extractor(store, settings, device: str, skill: str, frame) -> Any:
    """The feature extractor the skill's basis was fitted with (the session's for a new
    device); a capture of another size than the tour's cannot use that basis."""
    record = store.skill_record(device, skill)
    if record is None or not record.features:
        return settings.features
    from perception.features import PatchFeatures
    stored = dict(record.features)
    size = stored.pop("image_size", None)
    if size is not None and tuple(size) != (frame.width, frame.height):
        raise StoreError(f"'{skill}' on '{device}' was learned from {size[0]}x{size[1]} "
                         f"images; this camera gives {frame.width}x{frame.height} — use "
                         f"--image-size {size[0]}x{size[1]} or another store")
    return PatchFeatures.from_dict(stored)


def _basis(handles: dict[str, Any], request: LookRequest, raw: np.ndarray, frame) -> Any:
    store, settings = handles["store"], handles["settings"]
    device, skill = request.device, request.skill
    basis = stored_basis(store, device, skill)
    if basis is not None or not request.fit_basis:
        if basis is None:
            raise StoreError(f"skill '{skill}' on '{device}' has no PCA basis — run the home "
                             f"tour for '{device}' first")
        return basis
    from learning import PCABasis
    n = max(1, min(settings.pca_components, len(raw) - 1, raw.shape[1]))
    basis = PCABasis(n_components=n).fit(raw)
    complement = handles["registry"].get(skill).complement
    for name in (skill, complement):
        if stored_basis(store, device, name) is None:
            store.set_skill(device, name, basis=basis, features={
                **settings.features.to_dict(), "image_size": [frame.width, frame.height]})
    return basis
