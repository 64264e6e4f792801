// tessera-view's window and render loop (SDL2): events to camera and settings, a frame by the
// fast pipeline, the overlay and heat map drawn into it, presentation through a streaming
// texture.
#pragma once

#include "view_options.h"

namespace tessera::view {

// Loads the scene, opens the window and runs until it is closed (or --frames are done).
// Returns the exit status: 0, or 1 after printing what failed.
int run_viewer(const ViewOptions& options);

}  // namespace tessera::view
