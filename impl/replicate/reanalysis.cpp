#include "replicate/reanalysis.hpp"

#include <algorithm>
#include <map>

#include "core/error.hpp"

namespace rlrepro::replicate {

namespace fs = std::filesystem;

namespace {

std::vector<std::string> sorted_subfolders(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_directory()) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> reanalyze_archives(const EnginePaths& paths,
                                                                    const ReanalysisOptions& o,
                                                                    const CheckRunner& checks, std::ostream& out) {
  if (!fs::is_directory(o.archive)) fail("reanalyze: no run archive at ", o.archive.string());
  const std::vector<std::string> papers = list_papers(paths.source);
  std::vector<std::pair<std::string, std::string>> done;  // (paper, budget)
  for (const std::string& budget : sorted_subfolders(o.archive)) {
    if (o.budget && budget != *o.budget) continue;
    for (const std::string& paper : sorted_subfolders(o.archive / budget)) {
      if (std::find(papers.begin(), papers.end(), paper) == papers.end())
        fail("reanalyze: archive folder ", (o.archive / budget / paper).string(), " names no paper; papers: ",
             join(papers));
      done.emplace_back(paper, budget);
    }
  }
  if (done.empty())
    fail("reanalyze: nothing archived under ", o.archive.string(), o.budget ? " for budget " + *o.budget : "");
  std::map<std::string, Reference> refs;  // each paper loaded once
  for (const auto& [paper, budget] : done)
    if (!refs.count(paper)) refs.emplace(paper, load_paper(paths, paper));
  for (const auto& [paper, budget] : done) {
    EnginePaths p = paths;
    p.runs = o.archive / budget;
    analyze(p, refs.at(paper), budget, checks, out);
  }
  for (const auto& [paper, budget] : done) {
    EnginePaths p = paths;
    p.runs = o.archive / budget;
    report(p, refs.at(paper), budget, o.figures, out);
  }
  return done;
}

}  // namespace rlrepro::replicate
