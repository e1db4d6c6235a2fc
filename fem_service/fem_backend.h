#pragma once
// What every FEM backend provides behind the contract. A backend is compiled into its own
// executable (fem_<name>), so swapping backends means starting another process that speaks
// the same FEM side of mushy.v1; the heavy ones (deal.II) never touch the others' builds.
//
// Call order (enforced by FemService): setup → advance(1) → advance(2) → …, with save/restore
// of the whole backend state in between for implicit coupling.
#include <memory>
#include <string>
#include <vector>

#include "mushy/v1/mushy.pb.h"
#include "proto/wire/progress.h"
#include "support/param_text.h"

namespace mushy::fem {

class FemBackend {
 public:
  virtual ~FemBackend() = default;
  virtual std::string name() const = 0;
  virtual std::vector<std::string> capabilities() const = 0;

  // Validate the setup (throw std::invalid_argument naming the key and what is allowed) and
  // return the undeformed interface (increment 0).
  virtual v1::InterfaceState setup(const v1::FemSetup& setup) = 0;
  // After setup: the case keys the backend took, by key, read back from what it holds (not
  // from the request), in canonical text (support/param_text.h); FemService echoes them in
  // SetupReply.parameters.
  virtual ParamList parameters() const = 0;
  // Solve the next increment; throws std::runtime_error on a numerical failure.
  virtual v1::InterfaceState advance(const v1::FemAdvance& request, wire::Progress& progress) = 0;

  // The state a backend needs to redo an increment, as an opaque copyable value.
  struct State {
    virtual ~State() = default;
  };
  virtual std::unique_ptr<State> save() const = 0;
  virtual void restore(const State& state) = 0;
};

}  // namespace mushy::fem
