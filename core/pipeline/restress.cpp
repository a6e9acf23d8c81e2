#include "pipeline/restress.h"

#include "io/run_writer.h"
#include "particles/particle_set.h"
#include "pipeline/frame_stress.h"

namespace depostress {

RestressSummary restress_run(const RunReader& run, const Scene& scene, const std::vector<EvaluationSet>& sets,
                             const std::string& out_path) {
  const std::unique_ptr<SubstrateModel> evaluator = evaluator_for(scene, sets);
  const std::vector<int> frames = run.frames();  // checks every frame before the output exists
  RunWriter writer(out_path, scene.resolved_toml, run.path(), sets, /*write_particles=*/false);
  RestressSummary summary;
  summary.model = load_model_of(scene.output, scene.substrate);
  writer.write_load_model(summary.model);
  std::vector<FrameSeriesRow> rows;
  for (int f : frames) {
    const ContactLoads loads = run.contact_loads(f);
    const double time = run.frame_time(f);
    const FrameStress fs = evaluator->evaluate(loads);
    writer.write_frame(0, f, time, ParticleSet{}, loads, &fs);
    FrameSeriesRow row{time, fs.volume_metric, {}, static_cast<int>(loads.size())};
    for (const SetStress& s : fs.sets) row.peak_dev_norm.push_back(s.peak_dev_norm);
    rows.push_back(row);
  }
  writer.write_timeseries(0, {}, rows);
  summary.frames = frames.size();
  return summary;
}

}  // namespace depostress
