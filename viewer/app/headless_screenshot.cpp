#include "app/headless_screenshot.h"

#include <imgui.h>

#include <stdexcept>

#include "headless/osmesa_context.h"

namespace sss {

Image screenshot_headless(const ui::ExplorerParams& params, int width, int height, int frames,
                          const std::function<void(ExplorerApp&, const Image&)>& after) {
  std::string error;
  const auto context = OsMesaContext::create(width, height, &error);
  if (!context) throw std::runtime_error(error);
  ImGuiContext* imgui = ImGui::CreateContext();
  ImGui::StyleColorsDark();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  io.DisplaySize = ImVec2(static_cast<float>(width), static_cast<float>(height));
  io.DisplayFramebufferScale = ImVec2(1, 1);
  io.DeltaTime = 1.0f / 60;
  Image image;
  {
    ExplorerApp app;
    if (!app.init(context->api(), /*synchronous=*/true, &error)) {
      ImGui::DestroyContext(imgui);
      throw std::runtime_error(error);
    }
    app.params = params;
    app.reproducible = true;
    for (int f = 0; f < frames; ++f) {
      ImGui::NewFrame();
      app.build_ui();
      ImGui::Render();
      app.render(width, height);
    }
    image.width = width;
    image.height = height;
    image.rgba = context->read_rgba();
    image.renderer = context->renderer();
    if (after) {
      try {
        after(app, image);
      } catch (...) {
        ImGui::DestroyContext(imgui);
        throw;
      }
    }
  }
  ImGui::DestroyContext(imgui);
  return image;
}

}  // namespace sss
