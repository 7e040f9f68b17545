// The end of a farm: every frame read back whole and checked against what was asked (its size,
// its scene and frame number, this smash version), the temporaries of killed tasks swept away,
// and a summary of tasks, attempts, nodes, times and kernels. The exit status says whether every
// frame is there.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <set>
#include <smash/pipeline/exr.hpp>
#include <smash/version.hpp>

#include "farm/farm.hpp"

namespace smash::farm {

namespace fs = std::filesystem;

namespace {

// Why frame `f` is not a good frame of this farm ("" when it is).
std::string frame_problem(const Spec& spec, int f) {
    const std::string path = frame_path(spec, f);
    std::error_code ec;
    if (!fs::exists(path, ec)) return "missing";
    pipeline::ExrImage img;
    try {
        img = pipeline::read_exr(path);
    } catch (const std::exception& e) {
        return e.what();
    }
    if (img.width != spec.width || img.height != spec.height)
        return "it is " + std::to_string(img.width) + "x" + std::to_string(img.height) + ", not " +
               std::to_string(spec.width) + "x" + std::to_string(spec.height);
    const auto version_it = img.attributes.find("smashVersion");
    if (version_it == img.attributes.end() || version_it->second != version())
        return "its header is not from smash " + std::string(version());
    const auto key = img.attributes.find("smashRender");
    const std::string want = "scene=" + spec.scene + " frame=" + std::to_string(f) + " ";
    if (key == img.attributes.end() || key->second.rfind(want, 0) != 0)
        return "its header is not that of " + spec.scene + " frame " + std::to_string(f);
    return "";
}

// Temporary files of writes a kill cut short (".smash-PID-N.tmp"): no task runs any more.
int sweep_temporaries(const std::string& out) {
    int removed = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(out, ec)) {
        const std::string name = e.path().filename().string();
        if (name.rfind(".smash-", 0) == 0 && name.size() > 4 && name.compare(name.size() - 4, 4, ".tmp") == 0)
            removed += fs::remove(e.path(), ec) ? 1 : 0;
    }
    return removed;
}

}  // namespace

int verify_and_report(const Spec& spec, const Outcome& outcome) {
    const auto check_start = std::chrono::steady_clock::now();
    std::vector<int> bad;
    std::map<std::string, std::vector<int>> problems;  // problem -> frames, to say each once
    for (int f = 0; f < spec.frames; ++f) {
        std::string p = frame_problem(spec, f);
        if (p.empty()) continue;
        bad.push_back(f);
        // A read error names the file; group by what follows it.
        const size_t colon = p.find("': ");
        problems[colon == std::string::npos ? p : p.substr(colon + 3)].push_back(f);
    }
    const int swept = sweep_temporaries(spec.out);
    const double check_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - check_start).count();

    // Every attempt's status: nodes, times, kernels.
    std::map<std::string, int> nodes;
    double first = 0, last = 0, task_seconds = 0;
    int runs = 0, retries = 0;
    std::vector<std::string> kernels;
    for (int t = 0; t < spec.tasks; ++t) {
        const auto a = outcome.attempts.find(t);
        const int attempts = a == outcome.attempts.end() ? 0 : a->second;
        retries += std::max(0, attempts - 1);
        std::string line;
        for (int k = 0; k < attempts; ++k) {
            const auto s = read_status(spec.out, t, k);
            if (!s) {
                line += (line.empty() ? "" : "; ") + std::string("attempt ") + std::to_string(k) + " lost";
                continue;
            }
            ++runs;
            ++nodes[s->node];
            first = first == 0 ? s->start : std::min(first, s->start);
            last = std::max(last, s->end);
            task_seconds += s->end - s->start;
            char b[200];
            std::snprintf(b, sizeof b, "%sattempt %d: exit %d, %d rendered, %d kept, kernels %ld compiled / %ld loaded",
                          line.empty() ? "" : "; ", k, s->rc, s->rendered, s->kept, s->compiled, s->loaded);
            line += b;
        }
        kernels.push_back("  task " + std::to_string(t) + " (frames " + format_list(task_frames(spec, t)) +
                          "): " + (line.empty() ? "never ran" : line));
    }

    std::printf("smash-farm: %s: %d of %d frame(s) verified in %s (%dx%d, smash %s; read back in %.2f s)\n",
                spec.scene.c_str(), spec.frames - int(bad.size()), spec.frames, spec.out.c_str(), spec.width,
                spec.height, version(), check_s);
    std::string node_list;
    for (const auto& [n, c] : nodes) node_list += (node_list.empty() ? "" : ", ") + n + " (" + std::to_string(c) + ")";
    std::printf("smash-farm: %d task(s), %d resubmission(s), %d attempt(s) that ran; nodes: %s\n", spec.tasks, retries,
                runs, node_list.empty() ? "none" : node_list.c_str());
    if (runs > 0) {
        const double wall = last - first, since_submit = last - outcome.first_submitted;
        const int verified = spec.frames - int(bad.size());
        std::printf("smash-farm: %.2f s from the first task's start to the last one's end (%.2f s since the first "
                    "submission), %s per frame; %.2f s of task time\n",
                    wall, since_submit,
                    verified ? (std::to_string(int(wall * 1e3 / verified + 0.5)) + " ms").c_str() : "no time",
                    task_seconds);
    }
    std::printf("smash-farm: kernels per task (cache %s):\n", spec.cache.c_str());
    for (const std::string& k : kernels) std::printf("%s\n", k.c_str());
    if (swept)
        std::printf("smash-farm: removed %d temporary file(s) that killed tasks left in %s\n", swept, spec.out.c_str());

    // Tasks given up on, each cause once (a bad scene fails every task the same way).
    std::map<std::string, std::vector<int>> causes;
    for (const auto& [t, why] : outcome.given_up) causes[why].push_back(t);
    for (const auto& [why, tasks] : causes)
        std::fprintf(stderr, "smash-farm: task(s) %s of %d failed: %s\n", format_list(tasks).c_str(), spec.tasks,
                     why.c_str());
    if (bad.empty()) return 0;
    for (const auto& [why, frames] : problems)
        std::fprintf(stderr, "smash-farm: frame(s) %s: %s\n", format_list(frames).c_str(), why.c_str());
    std::fprintf(stderr, "smash-farm: %zu of %d frame(s) missing or bad: %s\n", bad.size(), spec.frames,
                 format_list(bad).c_str());
    return 1;
}

}  // namespace smash::farm
