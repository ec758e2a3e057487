"""Issue 11's drive point, shared by scripts/drive_timing_study (offline,
drive_experiment) and scripts/live_drive_study (live, run_demo): the rule a
run is judged by, and where the built tools are."""
import os

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PRECISION_SLACK = 0.02  # issue 11: precision no lower than 0.02 below the paper's


def holds(d_recall, d_precision):
    """The point on one run, from adaptive - paper: recall at least the paper's,
    precision at most PRECISION_SLACK below it."""
    return d_recall >= 0 and d_precision >= -PRECISION_SLACK


def built_tool(name):
    """Path of a built hdr_stereo executable (HDR_STEREO_BUILD_DIR as scripts/build)."""
    build = os.environ.get("HDR_STEREO_BUILD_DIR", os.path.join(REPO, "build"))
    return os.path.join(build, "devel", "lib", "hdr_stereo", name)
