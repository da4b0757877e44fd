// The surface does not depend on the number of OpenMP threads (docs/architecture.md
// conventions): blocks are each done by one thread and gathered in block order.
#include <gtest/gtest.h>
#include <omp.h>

#include "core/rng.h"
#include "spatial/hierarchical_hash.h"
#include "surface/surface_extractor.h"

using namespace tomato;
using namespace tomato::surface;

TEST(SurfaceThreads, OneAndTwoThreadsGiveTheSameMesh) {
    Rng rng(9);
    Vec3Array x;
    for (int i = 0; i < 20000; ++i)
        x.push_back(rng.uniformVec(Vec3(-0.1, 0.002, -0.1), Vec3(0.1, 0.08, 0.1)));
    // A membrane through the liquid, and one under it.
    Vec3Array mx = {Vec3(-1, 0.04, -1), Vec3(1, 0.04, -1), Vec3(1, 0.04, 1), Vec3(-1, 0.04, 1),
                    Vec3(-1, 0, -1),    Vec3(1, 0, -1),    Vec3(1, 0, 1),    Vec3(-1, 0, 1)};
    std::vector<spatial::TriangleIndices> mt = {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}};
    for (FieldKind kind : {FieldKind::ZhuBridson, FieldKind::Thesis}) {
        SurfaceSettings s;
        s.support = 0.02;
        s.spacing = 0.008;
        s.voxel = 0.004;
        s.field = kind;
        SurfaceMesh m[2];
        SurfaceStats st[2];
        for (int t = 0; t < 2; ++t) {
            omp_set_num_threads(t + 1);
            spatial::HierarchicalHash hash;
            SurfaceExtractor ex(s);
            st[t] = ex.extract(hash, x, {{&mx, &mt}}, m[t]);
        }
        omp_set_num_threads(2);
        ASSERT_GT(st[0].samples_corrected, 0);
        EXPECT_EQ(st[0].samples_corrected, st[1].samples_corrected);
        EXPECT_EQ(st[0].volume, st[1].volume);
        EXPECT_EQ(st[0].volume_raise, st[1].volume_raise);
        ASSERT_EQ(m[0].positions.size(), m[1].positions.size());
        ASSERT_EQ(m[0].triangles.size(), m[1].triangles.size());
        EXPECT_TRUE(m[0].positions == m[1].positions);
        EXPECT_TRUE(m[0].normals == m[1].normals);
        EXPECT_TRUE(m[0].triangles == m[1].triangles);
    }
}
