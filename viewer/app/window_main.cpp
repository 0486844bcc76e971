// The explorer window: GLFW, an OpenGL 3.3 core context, ImGui's GLFW platform backend,
// and our GL renderers (the same ones the headless path uses).
#include "app/window_main.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <imgui.h>

#include <atomic>
#include <cstdio>

#include "app/explorer_app.h"
#include "png_file.h"

namespace sss {
namespace {

void* glfw_proc(const char* name) { return reinterpret_cast<void*>(glfwGetProcAddress(name)); }

// Idling: a frame costs tens of milliseconds of CPU on a software GL, so the loop draws
// only when something changed. It sleeps in glfwWaitEvents while nothing moves on its
// own, and redraws at kAnimatingWaitSeconds while something does (Monte Carlo sampling, a
// measurement, a figure child, a held drag; a finished computation wakes it at once
// through glfwPostEmptyEvent). After an input event, or when the animation stops, it
// draws kSettleFrames frames at once: ImGui shows hover, active and released state a
// frame after the input that changed them, and lays out text a frame after it resizes.
constexpr int kSettleFrames = 2;
constexpr double kAnimatingWaitSeconds = 0.1;

std::atomic<bool> input_arrived{true};  // the callbacks below, or a result, set it

void note_input(GLFWwindow*) { input_arrived = true; }
void install_input_notes(GLFWwindow* window) {
  // ImGui's backend installs its callbacks after these and chains to them; 1.86 polls
  // the cursor position itself, so cursor motion is ours alone.
  glfwSetCursorPosCallback(window, [](GLFWwindow* w, double, double) { note_input(w); });
  glfwSetMouseButtonCallback(window, [](GLFWwindow* w, int, int, int) { note_input(w); });
  glfwSetScrollCallback(window, [](GLFWwindow* w, double, double) { note_input(w); });
  glfwSetKeyCallback(window, [](GLFWwindow* w, int, int, int, int) { note_input(w); });
  glfwSetCharCallback(window, [](GLFWwindow* w, unsigned) { note_input(w); });
  glfwSetCursorEnterCallback(window, [](GLFWwindow* w, int) { note_input(w); });
  glfwSetWindowFocusCallback(window, [](GLFWwindow* w, int) { note_input(w); });
  glfwSetFramebufferSizeCallback(window, [](GLFWwindow* w, int, int) { note_input(w); });
  glfwSetWindowRefreshCallback(window, note_input);
  glfwSetWindowContentScaleCallback(window, [](GLFWwindow* w, float, float) { note_input(w); });
}

}  // namespace

int run_window(std::ostream& err, const Session* session) {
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
  install_input_notes(window);
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  int status = 0;
  {
    ExplorerApp app;
    std::string error;
    const auto result_ready = [] {  // on the worker's thread
      input_arrived = true;
      glfwPostEmptyEvent();
    };
    if (!app.init(api, /*synchronous=*/false, &error, result_ready)) {
      err << "sss-explorer: " << error << "\n";
      status = 1;
    }
    if (session) app.apply_session(*session);
    int settle = kSettleFrames;
    bool animating = true;
    while (status == 0 && !glfwWindowShouldClose(window)) {
      if (settle > 0) glfwPollEvents();
      else if (animating) glfwWaitEventsTimeout(kAnimatingWaitSeconds);
      else glfwWaitEvents();
      if (input_arrived.exchange(false)) settle = kSettleFrames;
      else if (settle > 0) --settle;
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
      const bool still = !app.animating();
      if (animating && still) settle = kSettleFrames;  // the final state, laid out
      animating = !still;
    }
  }
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return status;
}

}  // namespace sss
