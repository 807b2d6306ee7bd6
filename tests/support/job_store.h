// The server's unit tests' store: a real SQLite file (migrated, WAL) in the test's own
// scratch directory, a ManualClock, and the catalog with one scene in it, as the job
// store needs before a job can name a scene (STYLE.md rule 13). Fixtures put what
// they test on top (a JobStateMachine, a JobRepository) and register workers.
#pragma once

#include <filesystem>
#include <string>

#include "common/clock.h"
#include "store/catalog.h"
#include "store/database.h"
#include "support/state_printers.h"
#include "support/test_paths.h"

namespace pf::test {

struct ScratchStore {
    // name: the scratch directory (test_paths.h); scene: the id of the scene stored.
    ScratchStore(const std::string& name, const std::string& scene, int cameras = 0)
        : dir(scratchDir(name)), db(dir / "photonfarm.db"), catalog(db, clock), sceneId(scene) {
        server::SceneRecord s;
        s.id = scene;
        s.format = "glb";
        s.cameras = cameras;
        catalog.addScene(s);
    }
    // A newly registered software worker (llvmpipe); its id.
    std::string addWorker(const std::string& name = "w") {
        return catalog.addWorker({"", name, "device:0", "llvmpipe", true}).id;
    }

    std::filesystem::path dir;
    ManualClock clock;
    server::Database db;
    server::Catalog catalog;
    std::string sceneId;
};

}  // namespace pf::test
