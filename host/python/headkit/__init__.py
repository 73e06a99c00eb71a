"""headkit for Python vision programs.

Frames, VAL locations, fixation, projection and stereo of the host library (radians, mm,
NumPy arrays of shape (N, 3) or (N, 2) for batches), and the head's device session
(degrees, as everywhere users type angles). `Simulator` starts headkit-sim for a program
or a test that has no head.
"""
import os
import shutil
import subprocess

from ._headkit import (  # noqa: F401  (the public API)
    BehindCamera,
    CommandRefused,
    DeviceFault,
    DeviceLost,
    DeviceTimeout,
    Error,
    HeadClient,
    Intrinsics,
    InvalidArgument,
    LinkBehind,
    ProtocolError,
    RobotConfig,
    SessionTakenOver,
    StereoRig,
    StereoStatus,
    __version__,
    SwayMotion,
    Unreachable,
    ValLocation,
    fixate,
    fixate_batch,
    fixation_jacobian,
    gaze_jacobian,
    project,
)


class Simulator:
    """headkit-sim (the firmware core against the plant models) on a pty, for a `with` block.

    The program is $HEADKIT_SIM, else headkit-sim on PATH. `port` is its pty. `args` go to
    headkit-sim (fault injection, the board name it reports: see headkit-sim --help).
    """

    def __init__(self, program=None, timeout_s=20.0, args=()):
        self.program = program or os.environ.get("HEADKIT_SIM") or shutil.which("headkit-sim")
        if not self.program:
            raise Error("headkit-sim not found: set HEADKIT_SIM or put it on PATH")
        self.timeout_s = timeout_s
        self.args = list(args)
        self.port = None
        self._process = None

    def __enter__(self):
        self._process = subprocess.Popen([self.program] + self.args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        line = self._process.stdout.readline()  # its first line: "port: /dev/pts/N"
        if not line.startswith("port: "):
            self.__exit__(None, None, None)
            raise Error("headkit-sim did not print its port (got %r)" % line)
        self.port = line[len("port: "):].strip()
        return self

    def __exit__(self, *exc):
        if self._process is not None:
            self._process.terminate()
            try:
                self._process.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self._process.kill()
            self._process = None
        return False
