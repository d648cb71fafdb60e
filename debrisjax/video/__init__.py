"""Synthetic videos of a simulated fall and the tracking of a body in a video: a fixed camera
(`Camera`), rendered frames (`render_frames`), H.264 files (`encode_video`, `read_video`) and
the tracker (`track_frames`). Needs the optional extra `video` (PyAV, OpenCV)."""

from ._camera import Camera as Camera
from ._camera import framing_camera as framing_camera
from ._codec import DEFAULT_CRF as DEFAULT_CRF
from ._codec import encode_video as encode_video
from ._codec import read_video as read_video
from ._fall import FilmedFall as FilmedFall
from ._fall import filmed_fall as filmed_fall
from ._render import background as background
from ._render import render_frames as render_frames
from ._silhouette import outline as outline
from ._track import TrackedPath as TrackedPath
from ._track import track_frames as track_frames
