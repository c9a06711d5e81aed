<mujoco>
  <!-- DUST (this variant only): plastic dust packed on both faces of the slot, a layer
       0.9 mm thick on each (assumption: chips from the moulding; the paper: dusts
       "reduce greatly the clearance"): the 0.5 mm clearance per side becomes a
       0.4 mm interference per side, taken up by the outer wall's flexure (40000 N/m:
       ~32 N of pinch, static), and dusty plastic on plastic rubs at mu = 0.8 (assumption:
       powder-contaminated PP, above the clean 0.25). Nothing else differs.
       How thick the dust must be for the paper's failure (cell-eval, active
       compliance, 0 to 2 mm of start error, 10 trials each): up to 0.75 mm a face the
       motor seats (80-100 %); from 0.8 mm it jams in the bore every time, tilted by
       the slide's bend, the deeper the thinner the dust (2.5, 4.8, 6.2 mm short of
       the seat at 0.8, 0.9, 1.0 mm). 0.9 mm is inside that range, not at its edge. -->
  <geom name="dust_inner" class="dust" type="box" size="0.00045 0.012 0.019" pos="-0.01205 0 0.019"/>
</mujoco>
