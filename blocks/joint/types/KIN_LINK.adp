<?xml version="1.0" encoding="UTF-8"?>
<AdapterType Name="KIN_LINK" Comment="Inverse kinematics between neighbouring joints: plug on the base side, socket on the tip side">
	<Identification Standard="61499-1"/>
	<VersionInfo Organization="jointblocks" Version="1.0" Author="jointblocks" Date="2026-12-14"/>
	<InterfaceList>
		<EventInputs>
			<Event Name="BWD" Type="Event" Comment="backward phase: flange pose and V from the next joint">
				<With Var="TIP"/>
				<With Var="V"/>
			</Event>
		</EventInputs>
		<EventOutputs>
			<Event Name="FWD" Type="Event" Comment="forward phase: eps for the next joint, in its F_(i-1)">
				<With Var="EPS"/>
			</Event>
		</EventOutputs>
		<InputVars>
			<VarDeclaration Name="TIP" Type="POSE" Comment="flange pose in the frame of the plug side, iT_n"/>
			<VarDeclaration Name="V" Type="MAT6" Comment="V_(i+1) in the flange frame F_n"/>
		</InputVars>
		<OutputVars>
			<VarDeclaration Name="EPS" Type="VEC6" Comment="residual twist [v; w]"/>
		</OutputVars>
	</InterfaceList>
</AdapterType>
