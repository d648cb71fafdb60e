"""H.264 video files of grey frames (PyAV: FFmpeg's libx264 and decoders)."""

import fractions
import io
import pathlib
from collections.abc import Iterable

import av
import numpy as np

CODEC = "libx264"
"""The encoder of `encode_video` (H.264)."""
PIXEL_FORMAT = "yuv420p"
"""The pixel format of the encoded frames (the one every player reads)."""
PRESET = "veryfast"
"""libx264's speed preset: at a given `crf` the quality is nearly that of "medium", the file
a few percent larger, the encoding 2.6 times faster (720x960 frames with noise)."""
DEFAULT_CRF = 18
"""Default constant rate factor of libx264 (0 lossless ... 51 worst; 18 is visually lossless)."""


def encode_video(
    frames: Iterable[np.ndarray], fps: float, crf: int = DEFAULT_CRF
) -> tuple[bytes, int]:
    """The MP4 file (bytes) of `frames` ((height, width) uint8 grey, all of one size) encoded
    as H.264 (`CODEC`, `PIXEL_FORMAT`, constant rate factor `crf`, `PRESET`, one frame every
    1 / `fps` s), and the number of frames in it. Held in memory: the caller writes the file
    (e.g. atomically)."""
    if not 0 <= crf <= 51:
        raise ValueError(f"crf = {crf!r}: must be an integer in [0, 51]")
    rate = fractions.Fraction(fps).limit_denominator(1001)
    buffer = io.BytesIO()
    count = 0
    with av.open(buffer, mode="w", format="mp4") as container:
        stream = None
        for frame in frames:
            if stream is None:
                check_frame_size(frame.shape)
                stream = container.add_stream(
                    CODEC, rate=rate, options={"crf": str(crf), "preset": PRESET}
                )
                stream.height, stream.width = frame.shape
                stream.pix_fmt = PIXEL_FORMAT
            picture = av.VideoFrame.from_ndarray(frame, format="gray").reformat(format=PIXEL_FORMAT)
            container.mux(stream.encode(picture))
            count += 1
        if stream is None:
            raise ValueError("encode_video: no frame to encode")
        container.mux(stream.encode(None))
    return buffer.getvalue(), count


def check_frame_size(shape: tuple[int, int]) -> None:
    """Raise ValueError unless a (height, width) frame can be encoded: both even (yuv420p
    halves the chroma planes) and at least 16 px."""
    height, width = shape
    if not (width >= 16 and height >= 16 and width % 2 == 0 and height % 2 == 0):
        raise ValueError(
            f"size = {width}x{height}: width and height must be even and at least 16 px "
            f"(H.264 in {PIXEL_FORMAT})"
        )


def read_video(path) -> tuple[np.ndarray, float]:
    """The frames of the video at `path` as (frames, height, width) uint8 grey levels
    (FFmpeg's conversion of any pixel format) and its frame rate [1/s] from the container
    (NaN when it states none). Holds every frame in memory. Raises ValueError for a file
    that is not a readable video."""
    path = pathlib.Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such video file")
    try:
        with av.open(str(path)) as container:
            if not container.streams.video:
                raise ValueError(f"{path}: the file has no video stream")
            stream = container.streams.video[0]
            rate = stream.average_rate or stream.guessed_rate
            frames = [frame.to_ndarray(format="gray") for frame in container.decode(stream)]
    except av.error.FFmpegError as exc:
        raise ValueError(f"{path}: not a readable video ({exc})") from None
    if not frames:
        raise ValueError(f"{path}: the video has no frame")
    return np.stack(frames), float(rate) if rate else float("nan")
