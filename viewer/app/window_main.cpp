// The explorer window: GLFW, an OpenGL 3.3 core context, ImGui's GLFW platform backend,
// and our GL renderers (the same ones the headless path uses).
#include "app/window_main.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <imgui.h>

#include <cstdio>

#include "app/explorer_app.h"
#include "png_file.h"

namespace sss {
namespace {

void* glfw_proc(const char* name) { return reinterpret_cast<void*>(glfwGetProcAddress(name)); }

}  // namespace

int run_window(std::ostream& err) {
  if (!glfwInit()) {
    err << "sss-explorer: cannot open a window (no display?)\n";
    return 3;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_SCALE_TO_MONITOR, GLFW_TRUE);  // HiDPI: size in screen coordinates
  GLFWwindow* window = glfwCreateWindow(1400, 880, "SSS Sphere Explorer", nullptr, nullptr);
  if (!window) {
    err << "sss-explorer: cannot create an OpenGL 3.3 core window\n";
    glfwTerminate();
    return 3;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(1);
  gl::Api api;
  const std::string missing = gl::load(&glfw_proc, api);
  if (!missing.empty()) {
    err << "sss-explorer: OpenGL entry point " << missing << " missing\n";
    return 1;
  }
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::StyleColorsDark();
  float xscale = 1, yscale = 1;
  glfwGetWindowContentScale(window, &xscale, &yscale);
  ImGui::GetStyle().ScaleAllSizes(xscale);
  ImGui::GetIO().FontGlobalScale = xscale;
  ImGui::GetIO().IniFilename = nullptr;
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  int status = 0;
  {
    ExplorerApp app;
    std::string error;
    if (!app.init(api, /*synchronous=*/false, &error)) {
      err << "sss-explorer: " << error << "\n";
      status = 1;
    }
    while (status == 0 && !glfwWindowShouldClose(window)) {
      glfwPollEvents();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      app.build_ui();
      ImGui::Render();
      int fw = 0, fh = 0;
      glfwGetFramebufferSize(window, &fw, &fh);
      app.render(fw, fh);
      const bool screenshot = ImGui::IsKeyPressed(GLFW_KEY_F12);
      if (screenshot || app.export_requested) {
        std::vector<unsigned char> rgba(static_cast<std::size_t>(fw) * fh * 4), flipped(rgba.size());
        api.PixelStorei(GL_PACK_ALIGNMENT, 1);
        api.ReadPixels(0, 0, fw, fh, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
        for (int y = 0; y < fh; ++y)
          std::copy(&rgba[(fh - 1 - y) * fw * 4], &rgba[(fh - y) * fw * 4], &flipped[y * fw * 4]);
        if (screenshot) {
          const char* path = "sss-explorer-screenshot.png";
          err << (write_png(path, fw, fh, flipped) ? "sss-explorer: wrote " : "cannot write ")
              << path << "\n";
        }
        if (app.export_requested) {
          app.export_requested = false;
          try {
            for (const std::string& f : app.export_figure(flipped, fw, fh, "sss-figure"))
              err << "sss-explorer: wrote " << f << "\n";
          } catch (const std::exception& e) {
            err << "sss-explorer: export failed: " << e.what() << "\n";
          }
        }
      }
      glfwSwapBuffers(window);
    }
  }
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return status;
}

}  // namespace sss
