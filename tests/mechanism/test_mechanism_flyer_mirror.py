"""The flyer's panel method mirrors one wing in prescribed flight and changes nothing."""

from dataclasses import replace

import numpy as np

from papilio.mechanism.flyer import FlyerConfig, flyer_aero_model, flyer_kinematics


def test_mirrored_flyer_wings_equal_the_full_computation() -> None:
    cfg = FlyerConfig()
    cfg = replace(cfg, aero=replace(cfg.aero, model="vlm", wake="free")).validate()
    kin = flyer_kinematics(cfg)
    dt = kin.period / cfg.run.steps_per_cycle
    loads = {}
    for mirror in (False, True):
        model = flyer_aero_model(cfg, mirror=mirror)
        series = []
        for k in range(30):
            ks = kin.surfaces(k * dt)
            step = model.start(0.0, ks) if k == 0 else model.step(k * dt, ks)
            series.append([x for ld in step for x in (ld.force, ld.moment)])
        loads[mirror] = np.array(series)
        # right wing, left wing; the left's nodes are papilio.geometry.mirror_nodes' (reversed)
        assert (model.mirror is not None) == mirror
        if mirror:
            assert model.mirror.pairs[0].reversed_columns
    scale = np.abs(loads[False]).max()
    assert np.abs(loads[True] - loads[False]).max() < 1e-12 * scale
