// The job kinds this build runs: each one is compiled in when its engine's library is
// linked (service/CMakeLists.txt sets RA_HAVE_<ENGINE>).
#include "service/job_kind.h"

namespace ra::service {

#if RA_HAVE_MCTS
void RegisterRankKind(JobKindRegistry& registry);
#endif
#if RA_HAVE_DQN
void RegisterTrainKind(JobKindRegistry& registry);
#endif
#if RA_HAVE_BASELINES && RA_HAVE_SOLVERS
void RegisterMpcKind(JobKindRegistry& registry);
#endif
#if RA_HAVE_TUNE
void RegisterTuneKind(JobKindRegistry& registry);
#endif

void RegisterBuiltinKinds([[maybe_unused]] JobKindRegistry& registry) {
#if RA_HAVE_MCTS
  RegisterRankKind(registry);
#endif
#if RA_HAVE_DQN
  RegisterTrainKind(registry);
#endif
#if RA_HAVE_BASELINES && RA_HAVE_SOLVERS
  RegisterMpcKind(registry);
#endif
#if RA_HAVE_TUNE
  RegisterTuneKind(registry);
#endif
}

}  // namespace ra::service
