#!/usr/bin/env python3
# Shows that each dc1394 backend test (and each exposure-transition test) catches
# the fault it is about: for every
# fix, undo it in the source (small edits), rebuild the test binary, run its
# test, and put the source back (from memory, not git, so that uncommitted
# work survives). Every line must say FAILED (or rc=124, killed after 20 s,
# for the bounded wait: without it the test never finishes).
#   nice -n 19 python3 test/dc1394_fault_injection.py [name filter...]
import os, subprocess, sys
W = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CAP = "src/camera/dc1394_capture.cpp"
STATE = "src/camera/dc1394_camera_state.cpp"
EXPO = "src/camera/dc1394_exposure.cpp"
CAM = "src/camera/dc1394_stereo_camera.cpp"
FRAME = "src/camera/dc1394_frame.cpp"
F7 = "src/camera/dc1394_format7.cpp"
TRANS = "src/exposure/exposure_transition.cpp"
BASIC, PAIR = "test_camera_dc1394", "test_camera_dc1394_pair"
SIM_TRANS = "test_exposure_transition"
# The transition rule with its per-eye comparison taken out (the detection off).
EYES_OFF = (TRANS, "if (frame.true_exposure && frame.true_exposure_right && frame.left_exposure_reported &&", "if (frame.true_exposure && frame.true_exposure_right && false &&")
CURVE_OFF = (TRANS, "if (*eye && !onTheCurve(**eye, space)) {", "if (*eye && !onTheCurve(**eye, space) && false) {")
# The level rule's decision taken out (eyes never apart by their levels).
LEVELS_OFF = ("src/exposure/eye_level_check.cpp", "  if (!apart && ratio->log_ratio) {", "  apart = false;\n  if (!apart && ratio->log_ratio) {")
# (name, [(file, fix, undone)], test filter, test binary)
muts = [
 # First pass.
 ("1 rings flushed", [(CAP, "const Dc1394Result result = flushDc1394Ring(*cameras[i].device, &dropped);", "const Dc1394Result result = Dc1394Result::success(); (void)dropped;")], "BothRingsAreEmptiedBeforeTheFirstPair", BASIC),
 ("1 stamps compared", [(CAP, "if (apart <= 0.5 * frame_period_s) return true;", "if (apart >= 0.0 * frame_period_s) return true;")], "EyeStampsAreComparedOnEveryGrabAndTheOlderFrameDropped", BASIC),
 ("2 bounded wait", [(CAP, "return 2.0 * frame_period_s + shutter_max_s;", "return 1e9 + 0 * (frame_period_s + shutter_max_s);")], "StalledCameraTimesOutAndIsReopenedWithinMaxFailures", BASIC),
 ("3 state reset", [(STATE, "  // A camera left transmitting fills the ring before we want frames.\n", "  if (error != nullptr) return true;\n")], "StateLeftByAnotherProgramIsResetBeforeUse", BASIC),
 ("4 byte order", [(STATE, "format->little_endian = (value & 1u) == 0;", "format->little_endian = false;")], "ImageDataFormatIsSetBigEndianSoTheEyeOrderHolds:*LittleEndianMono16*", BASIC),
 ("5 read back", [(EXPO, "if (!readBack(device, control, result, &held_raw, error)) return false;", "*result = value; held_raw = raw_written;")], "AppliedExposureIsReadBackAfterEveryCommand", BASIC),
 ("6 per-feature delays", [(EXPO, "if (!gain && frames(it->after_gain_s) >= gain_delay_) gain = it->exposure.gain_db;", "if (!gain && frames(it->after_gain_s) >= shutter_delay_) gain = it->exposure.gain_db;")], "FrameExposureCountsShutterAndGainDelaysInFrames", BASIC),
 ("7 rate read back", [(CAM, "  status_.frame_rate_hz = slowest_hz;", "  slowest_hz = 0.0;\n  status_.frame_rate_hz = slowest_hz;")], "Format7FrameRateIsReadBackFromTheCamera", BASIC),
 ("8 data depth", [(FRAME, "int bits = depth > 8 && depth <= 16 ? depth : 16;", "int bits = depth > 0 ? 16 : 16;")], "DeepMonoIsShiftedByItsDataDepth", BASIC),
 ("9 demosaic", [(FRAME, "return bayer.empty() ? mosaic : demosaicToGrey(mosaic, bayer);", "return bayer.empty() ? mosaic : mosaic;")], "BayerMosaicIsDemosaicedBeforeGrey", BASIC),
 ("10 auto_capable", [(CAM, "      if (!control->auto_capable) {\n        camera_auto_ = false;", "      if (false) {\n        camera_auto_ = false;"),
                      (EXPO, "    if (!control->auto_capable) {\n      *error", "    if (false) {\n      *error")], "CameraWithoutAutoModeStaysOpenAndManual", BASIC),
 # Second pass: a real pair.
 ("P1 packet computed", [(F7, "packet = roundUp(static_cast<int>((camera.frame_bytes + packets - 1) / packets), unit);", "packet = roundUp(camera.recommended_bytes, unit) + 0 * static_cast<int>(packets);")], "TwoFormat7CamerasAt25HzShareOneBus", PAIR),
 ("P1 bus bandwidth checked", [(F7, "if (plan->units_on_bus <= kDc1394BusUnitsPerCycle) return true;", "if (plan->units_on_bus > 0) return true;")], "ARateTheBusCannotCarrySaysWhatItNeededAndWhatFits:*AGivenPacketSize*", PAIR),
 ("P1 FRAME_RATE powered", [(F7, "if (info.on_off_capable) result = device.setFeaturePower(Dc1394Feature::kFrameRate, true);", "if (!info.on_off_capable) result = device.setFeaturePower(Dc1394Feature::kFrameRate, true);")], "Format7FrameRateFeatureIsPoweredOnAndSet", PAIR),
 ("P2 right eye's exposure", [(CAM, "if (images.size() > 1) frame->true_exposure_right = exposureOf(1);", "if (images.size() > 1) frame->true_exposure_right = exposureOf(0);")], "EachEyeHasItsOwnReadBackDelaysAndStamps", PAIR),
 ("P2 right eye's delays", [(CAM, "const auto shutter = measurement.shutterDelayFrames(i);\n    const auto gain = measurement.gainDelayFrames(i);", "const auto shutter = measurement.shutterDelayFrames(0 * i);\n    const auto gain = measurement.gainDelayFrames(0);")], "EachEyeHasItsOwnReadBackDelaysAndStamps", PAIR),
 ("P2 eye offset", [(CAM, "frame->eye_offset_s = images.size() > 1 ? images[1].stamp_s - images[0].stamp_s : 0.0;", "frame->eye_offset_s = 0.0;")], "EachEyeHasItsOwnReadBackDelaysAndStamps", PAIR),
 ("P3 iso_speed 800 said", [(F7, "iso_speed_mbps < 800 && packet <= dc1394SpeedMaxPacketBytes(800) &&", "iso_speed_mbps < 0 && packet <= dc1394SpeedMaxPacketBytes(800) &&")], "InterleavedXb3NeedsIso800", PAIR),
 ("P4 trigger period", [(CAM, "      frame_period_s_ = *period;", "      frame_period_s_ = frame_period_s_ + 0 * *period;")], "TriggerSetsTheFramePeriodNotFrameRate", PAIR),
 ("P4 period from fresh frames", [(CAM, "measured_period_.add(images[0].stamp_s, status_.frames_behind == 0);", "measured_period_.add(images[0].stamp_s, status_.frames_behind >= 0);")], "ASlowConsumerDoesNotHalveTheMeasuredRate", PAIR),
 ("P4 trigger timeout", [(CAM, "if (options_.external_trigger && !measured_period_.period()) return std::max(timeout, 2.0);", "if (!options_.external_trigger && !measured_period_.period()) return std::max(timeout, 2.0);")], "TriggerSetsTheFramePeriodNotFrameRate", PAIR),
 ("P4 source selection", [(STATE, "trigger.select_source = result.ok() && !sources.empty();", "trigger.select_source = result.ok() || !sources.empty();")], "CameraWithoutTriggerSourceSelectionOpensTriggered", PAIR),
 ("P5 vendor checked", [(STATE, "const bool point_grey = device.vendorId() == kDc1394PointGreyVendorId;", "const bool point_grey = device.vendorId() != 0;")], "PointGreyRegistersAreLeftAloneOnOtherVendorsCameras", PAIR),
 ("P6 ring backlog", [(CAM, "const double frames = std::max(0.0, std::floor(since / frame_period_s_ + 1e-6));", "const double frames = 0.0 * since;")], "FramesAlreadyInTheRingKeepTheExposureTheyWereTakenWith", PAIR),
 ("P6 backlog visible", [(CAM, "const int newer = static_cast<int>(std::floor(since_taken / frame_period_s_ + 1e-6));", "const int newer = static_cast<int>(0.0 * since_taken);")], "FramesAlreadyInTheRingKeepTheExposureTheyWereTakenWith", PAIR),
 ("P7 corrupt frames", [(CAM, "    if (*counters[i] != expected) {", "    if (*counters[i] != expected && false) {")], "ShiftedFramesAreCaughtByTheEmbeddedFrameCounter", PAIR),
 ("P8 white balance, sharpness", [(STATE, "quieten(device, Dc1394Feature::kWhiteBalance, false, error) &&\n         quieten(device, Dc1394Feature::kSharpness, false, error);", "true;")], "WhiteBalanceAndSharpnessAreTakenOutOfAuto", PAIR),
 # Exposure transitions: the same rule on the simulator and on the fake bus.
 ("T1 transitions detected (sim)", [EYES_OFF, CURVE_OFF], "SimFramesAreNeverMergedOrProbedUnderAWrongTag", SIM_TRANS),
 ("T2 transitions detected (fake bus)", [EYES_OFF, CURVE_OFF], "FramesWithTheEyesApartAreNeverMergedOrProbed", PAIR),
 # Without read-back: the eyes' levels tell them apart.
 ("T3 eyes apart by levels (sim)", [LEVELS_OFF], "WithoutReadBackFramesWithTheEyesApartAreNeverMergedOrProbed", SIM_TRANS),
 ("T4 eyes apart by levels (fake bus)", [LEVELS_OFF], "WithoutFrameInfoTheLevelsKeepEyesApartFramesOut", PAIR),
 ("P8 MSB-aligned depth", [(FRAME, "if (bits < 16 && msbAligned(values, bits)) bits = 16;", "if (bits < 0 && msbAligned(values, bits)) bits = 16;")], "MsbAlignedTwelveBitMonoKeepsItsTopByte", PAIR),
]
only = sys.argv[1:]
built = set()
for name, edits, test, binary in muts:
    if only and not any(o in name for o in only):
        continue
    originals = {}
    for f, old, new in edits:
        path = W + '/' + f
        src = originals.setdefault(path, open(path).read())
        current = open(path).read()
        assert old in current, (name, f, old)
        open(path, 'w').write(current.replace(old, new, 1))
    built.add(binary)
    try:
        b = subprocess.run(f"cd {W} && nice -n 19 cmake --build build --target {binary} -- -j2",
                           shell=True, capture_output=True, text=True)
        if b.returncode != 0:
            print(name, "BUILD FAILED", b.stdout[-2000:], b.stderr[-2000:])
            continue
        r = subprocess.run(f"cd {W} && timeout 20 build/devel/lib/hdr_stereo/{binary} "
                           f"--gtest_filter='*{test}*'", shell=True, capture_output=True, text=True)
        lines = [l for l in r.stdout.splitlines() if 'PASSED' in l or 'FAILED  ]' in l]
        print(f"{name}: mutated -> rc={r.returncode}", "; ".join(lines[:3]), flush=True)
    finally:
        for path, src in originals.items():
            open(path, 'w').write(src)
# The sources are whole again: rebuild the tests from them.
for binary in built:
    subprocess.run(f"cd {W} && nice -n 19 cmake --build build --target {binary} -- -j2",
                   shell=True, capture_output=True)
