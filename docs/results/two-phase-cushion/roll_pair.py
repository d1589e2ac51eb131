import sys, time
sys.path.insert(0, "/tmp/delta/tests"); sys.path.insert(0, "/tmp/delta")
import test_sph_two_phase as T
t0 = time.time()
try:
    T._violent_roll_survives("riemann pair", 0.005, two_phase="riemann", coefh_two_phase=None,
                             coefsound_two_phase=20.0, air_delta_interface="pair")
    print("ROLL PASSED", time.time() - t0)
except Exception as e:
    print("ROLL FAILED", type(e).__name__, e, time.time() - t0)
