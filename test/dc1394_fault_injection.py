#!/usr/bin/env python3
# Shows that each issue-16 test of test_camera_dc1394 catches the fault it is
# about: for every point, undo the fix in the source (one small edit), rebuild
# the test, run its test, and put the source back (from memory, not git, so
# that uncommitted work survives). Every line must say FAILED (or rc=124, killed after 20 s, for
# the bounded wait: without it the test never finishes).
#   nice -n 19 python3 test/dc1394_fault_injection.py [name filter...]
import os, subprocess, sys
W=os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
muts=[
 ("1 rings flushed", "src/camera/dc1394_capture.cpp", "const Dc1394Result result = flushDc1394Ring(*cameras[i].device, &dropped);", "const Dc1394Result result = Dc1394Result::success(); (void)dropped;", "BothRingsAreEmptiedBeforeTheFirstPair"),
 ("1 stamps compared", "src/camera/dc1394_capture.cpp", "if (apart <= 0.5 * frame_period_s) return true;", "if (apart >= 0.0 * frame_period_s) return true;", "EyeStampsAreComparedOnEveryGrabAndTheOlderFrameDropped"),
 ("2 bounded wait", "src/camera/dc1394_capture.cpp", "return 2.0 * frame_period_s + shutter_max_s;", "return 1e9 + 0 * (frame_period_s + shutter_max_s);", "StalledCameraTimesOutAndIsReopenedWithinMaxFailures"),
 ("3 state reset", "src/camera/dc1394_camera_state.cpp", "  // A camera left transmitting fills the ring before we want frames.\n", "  if (error != nullptr) return true;\n", "StateLeftByAnotherProgramIsResetBeforeUse"),
 ("4 byte order", "src/camera/dc1394_camera_state.cpp", "format->little_endian = (value & 1u) == 0;", "format->little_endian = false;", "ImageDataFormatIsSetBigEndianSoTheEyeOrderHolds:*LittleEndianMono16*"),
 ("5 read back", "src/camera/dc1394_exposure.cpp", "if (!readBack(device, control, result, &held_raw, error)) return false;", "*result = value; held_raw = raw_written;", "AppliedExposureIsReadBackAfterEveryCommand"),
 ("6 per-feature delays", "src/camera/dc1394_exposure.cpp", "if (!gain && inForce(*it, gain_delay_)) gain = it->exposure.gain_db;", "if (!gain && inForce(*it, shutter_delay_)) gain = it->exposure.gain_db;", "FrameExposureCountsShutterAndGainDelaysInFrames"),
 ("7 rate read back", "src/camera/dc1394_stereo_camera.cpp", "  status_.frame_rate_hz = slowest_hz;", "  slowest_hz = 0.0;\n  status_.frame_rate_hz = slowest_hz;", "Format7FrameRateIsReadBackFromTheCamera"),
 ("8 data depth", "src/camera/dc1394_frame.cpp", "const int bits = depth > 8 && depth <= 16 ? depth : 16;", "const int bits = depth > 0 ? 16 : 16;", "DeepMonoIsShiftedByItsDataDepth"),
 ("9 demosaic", "src/camera/dc1394_frame.cpp", "return bayer.empty() ? mosaic : demosaicToGrey(mosaic, bayer);", "return bayer.empty() ? mosaic : mosaic;", "BayerMosaicIsDemosaicedBeforeGrey"),
 ("10 auto_capable", "src/camera/dc1394_stereo_camera.cpp", "      if (!control->auto_capable) {\n        camera_auto_ = false;", "      if (false) {\n        camera_auto_ = false;", "CameraWithoutAutoModeStaysOpenAndManual"),
]
only = sys.argv[1:] 
for name,f,old,new,test in muts:
    if only and not any(o in name for o in only): continue
    path=W+'/'+f
    src=open(path).read()
    p2=W+'/src/camera/dc1394_exposure.cpp'; s2=open(p2).read()
    assert old in src, name
    open(path,'w').write(src.replace(old,new,1))
    # point 10 also needs the second check disabled
    if name.startswith('10'):
        open(p2,'w').write(s2.replace("    if (!control->auto_capable) {\n      *error","    if (false) {\n      *error",1))
    try:
        b=subprocess.run(f"cd {W} && nice -n 19 cmake --build build --target test_camera_dc1394 -- -j2",shell=True,capture_output=True,text=True)
        if b.returncode!=0:
            print(name, "BUILD FAILED", b.stdout[-2000:], b.stderr[-2000:]); continue
        r=subprocess.run(f"cd {W} && timeout 20 build/devel/lib/hdr_stereo/test_camera_dc1394 --gtest_filter='*{test}*'",shell=True,capture_output=True,text=True)
        lines=[l for l in r.stdout.splitlines() if 'PASSED' in l or 'FAILED  ]' in l]
        print(f"{name}: mutated -> rc={r.returncode}", "; ".join(lines[:3]))
    finally:
        open(path,'w').write(src)
        if name.startswith('10'): open(p2,'w').write(s2)
# The sources are whole again: rebuild the test from them.
subprocess.run(f"cd {W} && nice -n 19 cmake --build build --target test_camera_dc1394 -- -j2",
               shell=True, capture_output=True)
