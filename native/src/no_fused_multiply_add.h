#pragma once
// Internal. Included, after their other headers, by the .cpp files whose sums of products
// must round twice, as numpy and every other build round them: no fused multiply-adds
// (which round once), even where the target has them (AVX-512, arm64, -march=native
// builds). draw_stamps' three loops give the same bits because of it, and carried_stamps
// (BRUSH's stamps, which the add-on once made in numpy) puts each stamp exactly where
// map_particles puts its particle.
//
// The pragma governs what the translation unit defines after it.
#if defined(__clang__)
#pragma clang fp contract(off)
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif
