<?xml version="1.0"?>
<!-- No variation: the mission's own vehicle, world and targets; only the
     seeds change (run k: seed S+k). The baseline a robustness campaign is
     compared with, given as the VARY file of `aerondt campaign MISSION.xml`
     (format: missions/campaigns/robustness.xml). -->
<Vary name="nominal"/>
