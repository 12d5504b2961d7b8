#pragma once
// The moving-object tools of `robot`:
//   robot homography IMG_A IMG_B [--method M] [--model M] [--threshold PX] [--json]
//   robot stereo LEFT RIGHT [--max-disparity D] [--out disp.png] [--json]
//   robot detect-motion VIDEO|DIR [--out annotated.mp4|DIR] [--frames N] [--json]
namespace robot::app {
int homography_command(int argc, char** argv);
int stereo_command(int argc, char** argv);
int detect_motion_command(int argc, char** argv);
}  // namespace robot::app
