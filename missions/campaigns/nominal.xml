<?xml version="1.0"?>
<!-- No variation: the mission's own vehicle, world and targets, only the
     seeds change (run k: seed S+k). The baseline a robustness campaign is
     compared with:
       aerondt campaign missions/paper_single_point.xml \
         - -vary missions/campaigns/nominal.xml - -runs 20 - -out out/nominal
     (format: missions/campaigns/robustness.xml) -->
<Vary name="nominal"/>
