downtime:
  scheduled: [{night: 3, nights: 2}]
survey: {start: "2026-01-01"}
