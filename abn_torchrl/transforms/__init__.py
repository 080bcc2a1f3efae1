"""Transforms from the env's raw observations to the network's inputs, the training-only ones (stall termination,
teacher labels), and the replay buffer's n-step returns."""

from abn_torchrl.transforms.frame_stack import FrameStack, newest_frame
from abn_torchrl.transforms.input_select import INPUT_CHANNELS, INPUT_TYPES, SelectInput
from abn_torchrl.transforms.multistep import WorkerMultiStep, split_streams
from abn_torchrl.transforms.previous_action import PreviousAction
from abn_torchrl.transforms.segmentation import CLASS_COLORS, ENCODINGS, SegmentationToImage
from abn_torchrl.transforms.segnet import SegNetSegmentation
from abn_torchrl.transforms.stall_meter import StallMeter
from abn_torchrl.transforms.stall_termination import StallTermination, ended_by_stall
from abn_torchrl.transforms.subgoal import SubgoalEncoding
from abn_torchrl.transforms.teacher_label import TeacherLabel

__all__ = [
    "CLASS_COLORS",
    "ENCODINGS",
    "INPUT_CHANNELS",
    "INPUT_TYPES",
    "FrameStack",
    "PreviousAction",
    "SegNetSegmentation",
    "SegmentationToImage",
    "SelectInput",
    "StallMeter",
    "StallTermination",
    "SubgoalEncoding",
    "TeacherLabel",
    "WorkerMultiStep",
    "ended_by_stall",
    "newest_frame",
    "split_streams",
]
