"""Tests of abn_torchrl.transforms: standalone, on specs, and inside the real HomeNavEnv."""

from __future__ import annotations

import math

import pytest
import torch
from tensordict import TensorDict
from torchrl.data import Bounded, Composite, Unbounded
from torchrl.envs import Compose, TransformedEnv
from torchrl.envs.utils import check_env_specs

from abn_torchrl.envs import HomeNavEnv
from abn_torchrl.envs.factory import ConfigError, make_env
from abn_torchrl.transforms import CLASS_COLORS, INPUT_TYPES, SegmentationToImage, SelectInput, SubgoalEncoding

H, W = 4, 5
IMAGE_SIZE = 16
CHANNELS = {"rgb": 3, "depth": 1, "semantic": 3, "blind": 1}
CAMERAS = [name for name in INPUT_TYPES if name != "blind"]
# every class appears; row i, column j holds (i + j) % 3
SEMANTIC = (torch.arange(H)[:, None] + torch.arange(W)[None, :]).remainder(3).to(torch.uint8)


def apply(transform, **entries) -> TensorDict:
    return transform(TensorDict(entries, batch_size=[]))


# --- SegmentationToImage -----------------------------------------------------------------------


def test_onehot_encoding_marks_each_class_in_its_own_channel():
    image = apply(SegmentationToImage("onehot"), semantic=SEMANTIC)["semantic_image"]
    assert image.shape == (3, H, W) and image.dtype == torch.float32
    for c in range(3):
        assert torch.equal(image[c], SEMANTIC.eq(c).float())
    assert torch.equal(image.sum(0), torch.ones(H, W))


def test_color_encoding_paints_each_pixel_with_its_class_colour():
    image = apply(SegmentationToImage("color"), semantic=SEMANTIC)["semantic_image"]
    assert image.shape == (3, H, W) and image.dtype == torch.float32
    for i in range(H):
        for j in range(W):
            assert torch.equal(image[:, i, j], CLASS_COLORS[int(SEMANTIC[i, j])])


@pytest.mark.parametrize("encoding", ["onehot", "color"])
def test_segmentation_works_on_batched_input(encoding):
    batch = torch.stack([SEMANTIC, SEMANTIC.flip(0), SEMANTIC.flip(1)]).reshape(3, 1, H, W).expand(3, 2, H, W)
    transform = SegmentationToImage(encoding)
    image = apply(transform, semantic=batch.contiguous())["semantic_image"]
    assert image.shape == (3, 2, 3, H, W)
    single = apply(SegmentationToImage(encoding), semantic=SEMANTIC.flip(0))["semantic_image"]
    assert torch.equal(image[1, 1], single)


def test_segmentation_keeps_the_class_map_and_honours_custom_keys():
    out = apply(SegmentationToImage("onehot", in_key="seg", out_key="seg_img"), seg=SEMANTIC)
    assert set(out.keys()) == {"seg", "seg_img"}
    assert torch.equal(out["seg"], SEMANTIC)


def test_unknown_segmentation_encoding_is_rejected():
    with pytest.raises(ValueError, match="encoding must be one of .*'rgb'"):
        SegmentationToImage("rgb")


@pytest.mark.parametrize("batch", [(), (6,)])
def test_segmentation_spec_is_a_unit_bounded_three_channel_image(batch):
    spec = Composite(semantic=Bounded(0, 2, shape=(*batch, H, W), dtype=torch.uint8), shape=batch)
    out = SegmentationToImage().transform_observation_spec(spec)["semantic_image"]
    assert out.shape == (*batch, 3, H, W) and out.dtype == torch.float32
    assert (out.space.low == 0).all() and (out.space.high == 1).all()


# --- SubgoalEncoding ---------------------------------------------------------------------------


def test_subgoal_encoding_divides_the_angle_by_pi_and_clips_the_distance():
    subgoal = torch.tensor([[math.pi / 2, 1.0], [-math.pi, 5.0], [math.pi, 2.0], [0.0, 0.0], [-0.3, 0.5]])
    features = apply(SubgoalEncoding(max_distance=2.0), subgoal=subgoal)["subgoal_features"]
    expected = torch.tensor([[0.5, 0.5], [-1.0, 1.0], [1.0, 1.0], [0.0, 0.0], [-0.3 / math.pi, 0.25]])
    torch.testing.assert_close(features, expected)


def test_subgoal_encoding_uses_max_distance():
    features = apply(SubgoalEncoding(max_distance=4.0), subgoal=torch.tensor([0.0, 3.0]))["subgoal_features"]
    torch.testing.assert_close(features, torch.tensor([0.0, 0.75]))


@pytest.mark.parametrize("max_distance", [0.0, -1.0])
def test_subgoal_encoding_rejects_non_positive_max_distance(max_distance):
    with pytest.raises(ValueError, match="max_distance must be positive"):
        SubgoalEncoding(max_distance=max_distance)


@pytest.mark.parametrize("batch", [(), (4,)])
def test_subgoal_spec_bounds_angle_in_minus_one_one_and_distance_in_zero_one(batch):
    spec = Composite(subgoal=Unbounded(shape=(*batch, 2)), shape=batch)
    out = SubgoalEncoding().transform_observation_spec(spec)["subgoal_features"]
    assert out.shape == (*batch, 2) and out.dtype == torch.float32
    assert torch.equal(out.space.low, torch.tensor([-1.0, 0.0]).expand(*batch, 2))
    assert torch.equal(out.space.high, torch.ones(*batch, 2))


def test_subgoal_encoding_encodes_the_looked_ahead_pairs_like_the_sub_goal_before_the_appended_vectors():
    encode = SubgoalEncoding(max_distance=2.0, pair_keys=["subgoal_ahead"], append_keys=["stall"])
    td = apply(encode, subgoal=torch.tensor([math.pi / 2, 1.0]), subgoal_ahead=torch.tensor([-math.pi, 5.0, 0.3, 0.5]),
               stall=torch.tensor([0.7]))  # fmt: skip
    expected = torch.tensor([0.5, 0.5, -1.0, 1.0, 0.3 / math.pi, 0.25, 0.7])
    torch.testing.assert_close(td["subgoal_features"], expected)
    spec = Composite(subgoal=Unbounded(shape=(4, 2)), subgoal_ahead=Unbounded(shape=(4, 4)),
                     stall=Bounded(0.0, 1.0, shape=(4, 1)), shape=(4,))  # fmt: skip
    out = encode.transform_observation_spec(spec)["subgoal_features"]
    assert out.shape == (4, 7)
    assert torch.equal(out.space.low[0], torch.tensor([-1.0, 0.0, -1.0, 0.0, -1.0, 0.0, 0.0]))
    assert torch.equal(out.space.high, torch.ones(4, 7))


# --- SelectInput -------------------------------------------------------------------------------


def test_select_rgb_scales_to_unit_range_channels_first():
    rgb = torch.zeros(H, W, 3, dtype=torch.uint8)
    rgb[..., 0], rgb[..., 1], rgb[..., 2] = 255, 51, 0
    image = apply(SelectInput("rgb"), rgb=rgb)["image"]
    assert image.shape == (3, H, W) and image.dtype == torch.float32
    torch.testing.assert_close(image[:, 0, 0], torch.tensor([1.0, 0.2, 0.0]))
    assert image.min() >= 0 and image.max() <= 1


def test_select_rgb_works_on_batched_input():
    rgb = torch.randint(0, 256, (2, H, W, 3), dtype=torch.uint8)
    image = apply(SelectInput("rgb"), rgb=rgb)["image"]
    assert image.shape == (2, 3, H, W)
    torch.testing.assert_close(image[1, 2], rgb[1, ..., 2].float() / 255)


def test_select_depth_divides_by_max_depth_and_clips():
    depth = torch.tensor([0.0, 1.0, 2.5, 5.0, 9.0]).reshape(1, 1, 5).expand(1, H, 5).contiguous()
    image = apply(SelectInput("depth", max_depth=5.0), depth=depth)["image"]
    assert image.shape == (1, H, 5) and image.dtype == torch.float32
    torch.testing.assert_close(image[0, 0], torch.tensor([0.0, 0.2, 0.5, 1.0, 1.0]))
    image = apply(SelectInput("depth", max_depth=2.0), depth=depth)["image"]
    torch.testing.assert_close(image[0, 0], torch.tensor([0.0, 0.5, 1.0, 1.0, 1.0]))


def test_select_semantic_reads_the_segmentation_image():
    semantic_image = apply(SegmentationToImage("color"), semantic=SEMANTIC)["semantic_image"]
    out = apply(SelectInput("semantic"), semantic_image=semantic_image)
    assert out["image"].shape == (3, H, W) and out["image"].dtype == torch.float32
    assert torch.equal(out["image"], semantic_image)
    assert out["image"].min() >= 0 and out["image"].max() <= 1


RAW_SPECS = {
    "rgb": ("rgb", Bounded(0, 255, shape=(H, W, 3), dtype=torch.uint8)),
    "depth": ("depth", Bounded(0.0, 10.0, shape=(1, H, W), dtype=torch.float32)),
    "semantic": ("semantic_image", Bounded(0.0, 1.0, shape=(3, H, W), dtype=torch.float32)),
}


@pytest.mark.parametrize("input_type", CAMERAS)
def test_select_input_spec_is_a_unit_bounded_float_image(input_type):
    key, spec = RAW_SPECS[input_type]
    out = SelectInput(input_type).transform_observation_spec(Composite({key: spec}))["image"]
    assert out.shape == (CHANNELS[input_type], H, W) and out.dtype == torch.float32
    assert (out.space.low == 0).all() and (out.space.high == 1).all()


def test_blind_input_is_a_constant_zero_image_of_the_configured_size():
    spec = SelectInput("blind", image_size=8).transform_observation_spec(Composite(subgoal=Unbounded(shape=(2,))))
    assert spec["image"].shape == (1, 8, 8)
    out = apply(SelectInput("blind", image_size=8), subgoal=torch.tensor([0.3, 1.2]))
    assert out["image"].shape == (1, 8, 8) and not out["image"].any()


def test_select_rgb_spec_moves_channels_first_with_a_batch():
    spec = Composite(rgb=Bounded(0, 255, shape=(7, H, W, 3), dtype=torch.uint8), shape=(7,))
    assert SelectInput("rgb").transform_observation_spec(spec)["image"].shape == (7, 3, H, W)


@pytest.mark.parametrize(("input_type", "key"), [("depth", "depth"), ("semantic", "semantic_image"), ("rgb", "rgb")])
def test_select_input_missing_from_the_spec_raises_a_clear_key_error(input_type, key):
    spec = Composite(other=Unbounded(shape=(H, W)))
    with pytest.raises(KeyError, match=f"SelectInput\\('{input_type}'\\) needs '{key}' in the observations"):
        SelectInput(input_type).transform_observation_spec(spec)


def test_unknown_input_type_is_rejected():
    with pytest.raises(ValueError, match="input type must be one of .*'lidar'"):
        SelectInput("lidar")


def test_non_positive_max_depth_is_rejected():
    with pytest.raises(ValueError, match="max_depth must be positive"):
        SelectInput("depth", max_depth=0.0)


# --- inside the real env -----------------------------------------------------------------------


def network_transforms(input_type: str) -> Compose:
    steps = [SegmentationToImage("onehot")] if input_type == "semantic" else []
    select = SelectInput(input_type, max_depth=5.0, image_size=IMAGE_SIZE)
    return Compose(*steps, SubgoalEncoding(max_distance=2.0), select)


@pytest.fixture(scope="module", params=INPUT_TYPES)
def env(request):
    input_type = request.param
    sensors = () if input_type == "blind" else (input_type,)
    base = HomeNavEnv("empty_room", sensors=sensors, image_size=IMAGE_SIZE, planner_iterations=300, seed=0)
    return input_type, TransformedEnv(base, network_transforms(input_type))


def test_reset_output_already_holds_the_transformed_keys(env):
    input_type, env = env
    td = env.reset()
    image = td["image"]
    assert image.shape == (CHANNELS[input_type], IMAGE_SIZE, IMAGE_SIZE) and image.dtype == torch.float32
    assert image.min() >= 0 and image.max() <= 1
    features = td["subgoal_features"]
    assert features.shape == (2,)
    assert -1 <= features[0] <= 1 and 0 <= features[1] <= 1
    torch.testing.assert_close(features[0], td["subgoal"][0] / math.pi)


def test_reset_image_is_computed_from_the_rendered_sensor(env):
    input_type, env = env
    td = env.reset()
    if input_type == "rgb":
        expected = td["rgb"].permute(2, 0, 1).float() / 255
    elif input_type == "depth":
        expected = (td["depth"] / 5.0).clamp(0, 1)
    elif input_type == "blind":
        assert not {"rgb", "depth", "semantic"} & set(td.keys())  # no camera is rendered
        expected = torch.zeros(1, IMAGE_SIZE, IMAGE_SIZE)
    else:
        expected = torch.nn.functional.one_hot(td["semantic"].long(), 3).permute(2, 0, 1).float()
    torch.testing.assert_close(td["image"], expected)


def test_step_output_holds_the_transformed_keys(env):
    input_type, env = env
    rollout = env.rollout(3, break_when_any_done=False)
    assert rollout["next", "image"].shape == (3, CHANNELS[input_type], IMAGE_SIZE, IMAGE_SIZE)
    assert rollout["next", "subgoal_features"].shape == (3, 2)


def test_env_specs_pass_check_env_specs(env):
    check_env_specs(env[1], seed=0)


def test_observation_spec_has_the_new_keys_with_their_shapes(env):
    input_type, env = env
    spec = env.observation_spec
    assert spec["image"].shape == (CHANNELS[input_type], IMAGE_SIZE, IMAGE_SIZE)
    assert spec["image"].dtype == torch.float32
    assert spec["subgoal_features"].shape == (2,)
    if input_type == "semantic":
        assert spec["semantic_image"].shape == (3, IMAGE_SIZE, IMAGE_SIZE)


def test_select_input_for_a_sensor_the_env_does_not_render_raises_key_error():
    base = HomeNavEnv("empty_room", sensors=("rgb",), image_size=IMAGE_SIZE, planner_iterations=300)
    env = TransformedEnv(base, SelectInput("depth"))
    with pytest.raises(KeyError, match="SelectInput\\('depth'\\) needs 'depth'"):
        env.observation_spec  # noqa: B018 - the spec is built on access


# --- make_env ----------------------------------------------------------------------------------


def env_config(**overrides) -> dict:
    return {"layout": "empty_room", "image_size": IMAGE_SIZE, "planner_iterations": 300, **overrides}


@pytest.mark.parametrize("input_type", INPUT_TYPES)
def test_make_env_builds_a_checked_env_for_each_input(input_type):
    env = make_env(env_config(input=input_type), seed=0)
    assert env.base_env.config.sensors == (() if input_type == "blind" else (input_type,))
    td = env.reset()
    assert td["image"].shape == (CHANNELS[input_type], IMAGE_SIZE, IMAGE_SIZE)
    assert td["subgoal_features"].shape == (2,)
    assert env.observation_spec["image"].shape == td["image"].shape
    check_env_specs(env, seed=0)


@pytest.mark.parametrize(("input_type", "extras"), [("semantic", ["rgb", "semantic"]), ("blind", ["depth"])])
def test_make_env_renders_the_extra_sensors_beside_the_input(input_type, extras):
    extra = extras[0]
    env = make_env(env_config(input=input_type, extra_sensors=extras), seed=0)
    assert env.base_env.config.sensors == ((extra,) if input_type == "blind" else (input_type, extra))
    shape = {"rgb": (IMAGE_SIZE, IMAGE_SIZE, 3), "depth": (1, IMAGE_SIZE, IMAGE_SIZE)}[extra]
    assert env.observation_spec[extra].shape == shape
    rollout = env.rollout(3, break_when_any_done=False)
    assert rollout[extra].shape == rollout["next", extra].shape == (3, *shape)
    assert rollout["next", extra].float().std() > 0  # rendered, not a placeholder
    assert rollout["image"].shape == (3, CHANNELS[input_type], IMAGE_SIZE, IMAGE_SIZE)  # the input is unchanged
    check_env_specs(env, seed=0)


def test_make_env_passes_the_semantic_encoding_on():
    td = make_env(env_config(input="semantic", semantic_encoding="color"), seed=0).reset()
    expected = CLASS_COLORS[td["semantic"].long()].permute(2, 0, 1)
    torch.testing.assert_close(td["image"], expected)


def test_make_env_with_an_unknown_input_raises_config_error():
    with pytest.raises(ConfigError, match=r"env\.input: unknown input type 'lidar'"):
        make_env(env_config(input="lidar"))


def test_make_env_with_non_positive_max_depth_raises_config_error():
    with pytest.raises(ConfigError, match=r"env\.max_depth must be positive"):
        make_env(env_config(input="depth", max_depth=0))
