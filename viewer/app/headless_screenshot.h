// The whole explorer window rendered offscreen through OSMesa: the same ExplorerApp,
// panels and renderers as the window, computing synchronously.
#pragma once

#include <functional>

#include "app/explorer_app.h"
#include "headless/headless_render.h"

namespace sss {

// Runs `frames` frames of the explorer at width × height with `params` and returns the
// last. Throws std::runtime_error when no GL context can be made.
// `after`, when given, runs with the app and the image before the context goes away.
Image screenshot_headless(const ui::ExplorerParams& params, int width, int height, int frames = 3,
                          const std::function<void(ExplorerApp&, const Image&)>& after = {});

}  // namespace sss
